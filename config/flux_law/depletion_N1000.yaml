# Bed depletion (issue 26, item 2): does a strong wind empty a bed of 1000 grains (the default
# 500 is two layers in the 250 D box)? The saturated flux at strong winds, to 3 % or the
# cap; the 500-grain runs are those of saturated.yaml (the same runs); flux records
# committed. Seeds 1-4 at 0.1, 0.3 and 0.45 answered the question (docs/flux_law.md: the
# 500-grain bed gives 3 % more flux at 0.3 and 12 % more at 0.45, the bed nearly emptied);
# seeds 5-8 and theta 0.15 and 0.2 give the flux law its points from this deeper bed
# (8 seeds at every theta from 0.1 up).
#   make flux-law
name: depletion_N1000
thetas: [0.1, 0.15, 0.2, 0.3, 0.45]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
duration: 20.0   # s, the cap
dump: false
records: [flux]
parameters:
  contact_model: normal
  n_grains: 1000
  flux_precision: 0.03
  flux_min_time: 2.0     # s
