# Issue 40, item 4: the saturated flux of the 3D bed L_z = 4 D wide (2000 grains) at six
# theta up to 0.1 with 4 seeds, every run until its flux is known to 3 % or the cap (as the
# 2D flux law, config/flux_law/saturated.yaml); its flux records give the 2D T with the same
# q~ at the same theta.
#   make three-d-flux
name: flux_Lz4
thetas: [0.02, 0.03, 0.04, 0.05, 0.07, 0.1]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 20.0   # s, the cap
dump: false
records: [flux]
parameters:
  contact_model: normal
  flux_precision: 0.03
  flux_min_time: 2.0
  dimension: 3
  box_depth: 4.0
  n_grains: 2000
