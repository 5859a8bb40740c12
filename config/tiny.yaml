# A tiny sweep for the test suite: two theta values, one seed, short runs.
name: tiny
thetas: [0.005, 0.1]
scenes: [plain]
seeds: [1]
duration: 0.1
dump: true
parameters:
  dump_interval: 0.05
