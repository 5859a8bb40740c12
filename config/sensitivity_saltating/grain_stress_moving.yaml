# Sensitivity of the onset (issue 24, item 4), one factor from the defaults: grain_stress = moving, the
# lifetime of the saltating state: each seed's state after 2 s at theta = 0.03 from rest
# (well above every onset seen) continued at lower theta until transport dies or the cap,
# placed by the adaptive onset search (analysis/survival/onset_search.py): the coarse pass below (4
# seeds on a 0.002 grid), then rounds of 4 where they decide the saltating state's
# theta_50 (at least 40 runs, at most 80). Compare with studies/statistics/normal_saltating.
#   make sensitivity   (after the searches from rest)
name: grain_stress_moving
thetas: [0.03]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 2.0    # s at theta = 0.03 from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.03
  # around the onset from rest under this rule (theta_50 = 0.0050, docs/sensitivity.md), not
  # the defaults' band: the coarse pass there would be 24 runs alive to the cap
  thetas: [0.002, 0.003, 0.004, 0.005, 0.006, 0.007]
  duration: 10.0  # s, the cap
search: {}
parameters:
  contact_model: normal
  grain_stress: moving
