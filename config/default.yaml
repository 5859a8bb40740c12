# The quick sweep of `make study`: about 4 minutes on 2 cores, set-up included.
# Keys are checked against saltation/study_config.py; `parameters` takes any name of
# `saltation params` (units there).
name: quick
thetas: [0.005, 0.0075, 0.01, 0.015, 0.02, 0.05, 0.1]
scenes: [plain]
seeds: [1]
duration: 2.0        # s of physical time per run (runs stop early once transport dies)
dump: true
continuation:        # step theta down from the saltating state at theta = 0.02
  from_theta: 0.02
  thetas: [0.01, 0.0075, 0.005]
  duration: 1.0      # s per step
# figure 6, on a bed of its own of 1000 grains (n_grains): this wind empties the default
# bed of 500 (docs/flux_law.md, bed depletion)
strong_wind:
  u_star: 1.4        # m/s
  duration: 0.5      # s
parameters:
  dump_interval: 0.1 # s
