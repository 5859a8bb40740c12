# Finite-size scaling of the onset (issue 25, item 1): long caps for the saltating state in
# the default box (250 D, 500 grains), the cap the divergence test of claim 3 asks for (its
# power reaches 0.985 with 100 s caps and 40 runs per theta, against 0.32 at 10 s:
# docs/statistics/README.md, "Each test with its power"), at the three theta nearest the
# saltating state's theta_50 (0.0154, 0.0138 - 0.0170, after 21 runs of
# config/sensitivity_saltating/defaults.yaml, whose states are made as these are), 12 seeds
# each: a fixed design, not a search. Every seed's state is made 2 s at theta = 0.03 from
# rest and continued until transport dies or the cap.
#   make finite-size-long   (about 5 - 14 core-hours: up to 100 s a run)
name: long_L250
thetas: [0.03]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
duration: 2.0    # s at theta = 0.03 from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.03
  thetas: [0.014, 0.015, 0.016]
  duration: 100.0  # s, the cap
parameters:
  contact_model: normal
