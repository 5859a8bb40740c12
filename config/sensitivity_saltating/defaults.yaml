# Sensitivity of the onset (issue 24, item 4): the defaults' saltating state, made as the
# other factors' are (each seed's state after 2 s at theta = 0.03 from rest, continued at
# lower theta until transport dies or the cap of 10 s; studies/statistics/normal_saltating
# made its states at 0.02), placed by the adaptive onset search (analysis/survival/onset_search.py).
#   make sensitivity   (after the searches from rest)
name: defaults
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
