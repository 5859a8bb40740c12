# Bed depletion (issue 26, item 2): does a strong wind empty a bed of 2000 grains (the default
# 500 is two layers in the 250 D box)? The saturated flux at three strong winds, 4 seeds,
# to 3 % or the cap; the 500-grain runs are those of saturated.yaml (the same runs);
# flux records committed.
#   make flux-law
name: depletion_N2000
thetas: [0.1, 0.3, 0.45]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 20.0   # s, the cap
dump: false
records: [flux]
parameters:
  contact_model: normal
  n_grains: 2000
  flux_precision: 0.03
  flux_min_time: 2.0     # s
