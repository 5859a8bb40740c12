# Issue 38, item 2: every start at T_letter = 0.2 D (rest_T0.2.yaml). The lift scene from
# rest (C_l = 0.425 C_d): the letter's theta_t there. The grid reaches down to
# 0.026, as lift at 0.25 D lived to 0.76 of its onset from rest. The adaptive onset search
# (analysis/survival/onset_search.py): fine_step and target_width scaled as rest_T0.2's.
#   make thickness    (every config/sensitivity_thickness/*.yaml, resumable)
name: lift_T0.2
thetas: [0.026, 0.032, 0.038, 0.044, 0.05, 0.056]
scenes: [lift]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap
dump: false
records: [rest]
search: {fine_step: 0.003, target_width: 0.004}
parameters:
  contact_model: normal
  system_thickness: 0.2
