# Finite-size scaling of the onset (issue 25): box width L = 1000 D with n_grains = 2 L/D = 2000
# (the same bed depth as the defaults' 250 D and 500 grains; the same grains released per length), starts from rest, the adaptive
# onset search (analysis/survival/onset_search.py): the coarse pass below, then rounds of 4 runs where
# they decide theta_50 (at least 60 runs here, at most 80). Made with the defaults as the
# sensitivity study (issue 24) leaves them; the 250 D point is studies/statistics/normal_rest.
#   make finite-size
name: rest_L1000
# the coarse pass lower than at the other widths: the edge falls with L (125 D 0.0196, 250 D
# 0.0146, and at 500 D every start from rest lived to the cap from theta = 0.012 up), and a
# start that lives costs about 6 core-minutes here, one that dies a few seconds
thetas: [0.006, 0.008, 0.01, 0.012]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap
dump: false
records: [rest]
search: {min_runs: 60}   # issue 25 asks theta_50 from >= 60 runs at each width
parameters:
  contact_model: normal
  box_width: 1000.0
  n_grains: 2000
  n_released: 40   # 10 per 250 D, as the defaults: the same release per length
