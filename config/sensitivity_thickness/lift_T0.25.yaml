# Issue 38: the system thickness T = 0.25 D from every start.
# The lift scene from rest (lift force C_l = 0.425
# C_d, lift_ratio's default; the letter's claim 2).
# The adaptive onset search (analysis/survival/onset_search.py): a coarse pass of 4 seeds on a grid
# around theta_50 from rest at this thickness (0.0378, config/sensitivity/system_thickness_*;
# grid, fine_step and target_width scaled with it: the same relative precision as at 1 D),
# then rounds of 4 runs where they decide theta_50 (at least 40 runs, at most 80).
#   make thickness    (every config/sensitivity_thickness/*.yaml, resumable)
name: lift_T0.25
thetas: [0.026, 0.03, 0.034, 0.038, 0.042, 0.046]
scenes: [lift]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap
dump: false
records: [rest]
search: {fine_step: 0.002, target_width: 0.003}
parameters:
  contact_model: normal
  system_thickness: 0.25
