# Finite-size scaling of the onset (issue 25, item 1): lifetimes of the saltating state in
# the 1000 D box (n_grains = 2 L/D = 2000, the defaults' bed depth) with 30 s caps, at the
# same three theta as the 250 D box's long caps (config/finite_size/long_L250.yaml), which
# bracket the 250 D theta_50 (0.0146 from rest, 0.0152 saltating): the median lifetime and
# the decay rate at fixed theta against L are what the finite-size report compares. If the
# 1000 D search from rest (rest_L1000.yaml) puts theta_50 more than 0.001 outside
# 0.014 - 0.016, move these thetas to the three nearest it. A fixed design, 12 seeds each.
# Every seed's state is made 2 s at theta = 0.03 from rest and continued until transport
# dies or the cap.
#   make finite-size-long LONG=long_L1000   (up to 36 x 30 s x about 45 CPU s per simulated
#   s, 4 x the 250 D box's 10.6 (an estimate until runs measure it) = 13.5 core-hours at
#   most; less as runs die)
name: long_L1000
thetas: [0.03]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
duration: 2.0    # s at theta = 0.03 from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.03
  thetas: [0.014, 0.015, 0.016]
  duration: 30.0  # s, the cap (issue 25: >= 30 s at 1000 D)
parameters:
  contact_model: normal
  box_width: 1000.0
  n_grains: 2000
  n_released: 40   # 10 per 250 D, as the defaults: the same release per length
