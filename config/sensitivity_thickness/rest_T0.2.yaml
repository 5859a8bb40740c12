# Issue 38, item 2: T_letter, the thickness at which the plain start from rest gives the
# letter's theta_c = 0.048. Interpolated between the searches at 0.125 D (0.0854) and 0.25 D
# (0.0378) it falls at 0.204 D; this search measures theta_50 from rest at T = 0.2 D (a second
# one on the other side of 0.048 brackets it). The adaptive onset search
# (analysis/survival/onset_search.py): coarse grid around 0.048, fine_step and target_width scaled with
# it (the same relative precision as at 1 D), at least 40 runs, at most 80.
#   make thickness    (every config/sensitivity_thickness/*.yaml, resumable)
name: rest_T0.2
thetas: [0.034, 0.04, 0.046, 0.052, 0.058, 0.064]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap
dump: false
records: [rest]
search: {fine_step: 0.003, target_width: 0.004}
parameters:
  contact_model: normal
  system_thickness: 0.2
