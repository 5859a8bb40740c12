# A tiny sweep for the test suite: two theta values, one seed, short runs, one
# continuation step, one lifetime run and a short strong-wind run, so every rule runs once.
name: tiny
thetas: [0.005, 0.1]
scenes: [plain]
seeds: [1]
duration: 0.1
dump: true
checkpoint_interval: 0.02  # s: the killed-and-resumed test resumes a run from a checkpoint
continuation:
  from_theta: 0.1
  thetas: [0.05]
  duration: 0.05
lifetime:            # the saturated state at 0.1 continued at 0.05 (analysis/survival/records.py)
  from_theta: 0.1
  thetas: [0.05]
  duration: 0.03
strong_wind:
  u_star: 1.4
  duration: 0.03
parameters:
  dump_interval: 0.02
