# Issue 38, item 2: every start at T_letter = 0.2 D, where the plain start from rest gives
# the letter's theta_c = 0.048 within its interval (rest_T0.2.yaml). The saltating state:
# each seed's state after 2 s at theta = 0.096 (twice that onset), continued at lower theta
# until transport dies or the cap of 10 s; the grid reaches down to 0.026, as the saltating
# state at 0.125 D lived to 0.64 of its onset from rest. The adaptive onset search
# (analysis/survival/onset_search.py): fine_step and target_width scaled as rest_T0.2's.
#   make thickness    (every config/sensitivity_thickness/*.yaml, resumable)
name: saltating_T0.2
thetas: [0.096]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 2.0    # s at from_theta from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.096
  thetas: [0.026, 0.032, 0.038, 0.044, 0.05, 0.056]
  duration: 10.0  # s, the cap
search: {fine_step: 0.003, target_width: 0.004}
parameters:
  contact_model: normal
  system_thickness: 0.2
