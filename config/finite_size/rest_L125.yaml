# Finite-size scaling of the onset (issue 25): box width L = 125 D with n_grains = 2 L/D = 250
# (the same bed depth as the defaults' 250 D and 500 grains; the same grains released per length), starts from rest, the adaptive
# onset search (analysis/survival/onset_search.py): the coarse pass below, then rounds of 4 runs where
# they decide theta_50 (at least 60 runs here, at most 80). Made with the defaults as the
# sensitivity study (issue 24) leaves them; the 250 D point is studies/statistics/normal_rest.
#   make finite-size
name: rest_L125
thetas: [0.01, 0.012, 0.014, 0.016, 0.018, 0.02]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap
dump: false
records: [rest]
search: {min_runs: 60}   # issue 25 asks theta_50 from >= 60 runs at each width
parameters:
  contact_model: normal
  box_width: 125.0
  n_grains: 250
  n_released: 5   # 10 per 250 D, as the defaults: the same release per length
