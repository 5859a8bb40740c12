# Finite-size scaling of the onset (issue 25, item 1): lifetimes of the saltating state in
# the 1000 D box (n_grains = 2 L/D = 2000, the defaults' bed depth) with 30 s caps, at the
# three theta nearest the 1000 D box's theta_50: 0.0100 (0.0092 - 0.0114) from rest after
# the first 13 runs of rest_L1000.yaml, and 0.0102 where the line in 1/L through the 125,
# 250 and 500 D edges puts it (docs/finite_size.md). If rest_L1000.yaml's finished theta_50
# lies more than 0.001 outside 0.009 - 0.011, move these thetas to the three nearest it
# before the runs start. The median lifetime and the decay rate at fixed theta against L
# are what the finite-size report compares (the 250 D long caps, long_L250.yaml, sit at
# that box's edge, 0.014 - 0.016). A fixed design, 12 seeds each. Every seed's state is made
# 2 s at theta = 0.03 from rest and continued until transport dies or the cap.
#   make finite-size-long LONG=long_L1000   (up to 36 x 30 s x about 40 CPU s per simulated
#   s (docs/benchmarks/box_cost.md) = 12 core-hours at most; less as runs die)
name: long_L1000
thetas: [0.03]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
duration: 2.0    # s at theta = 0.03 from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.03
  thetas: [0.009, 0.010, 0.011]
  duration: 30.0  # s, the cap (issue 25: >= 30 s at 1000 D)
parameters:
  contact_model: normal
  box_width: 1000.0
  n_grains: 2000
  n_released: 40   # 10 per 250 D, as the defaults: the same release per length
