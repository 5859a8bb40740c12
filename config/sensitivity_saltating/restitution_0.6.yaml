# Sensitivity of the onset (issue 24, item 4), one factor from the defaults: restitution = 0.6, the
# lifetime of the saltating state: each seed's state after 2 s at theta = 0.03 from rest
# (well above every onset seen) continued at lower theta until transport dies or the cap,
# placed by the adaptive onset search (analysis/survival/onset_search.py): the coarse pass below (4
# seeds on a 0.002 grid), then rounds of 4 where they decide the saltating state's
# theta_50 (at least 40 runs, at most 80). Compare with studies/statistics/normal_saltating.
#   make sensitivity   (after the searches from rest)
name: restitution_0.6
thetas: [0.03]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 2.0    # s at theta = 0.03 from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.03
  thetas: [0.01, 0.012, 0.014, 0.016, 0.018, 0.02]
  duration: 10.0  # s, the cap
search: {}
parameters:
  contact_model: normal
  restitution: 0.6
