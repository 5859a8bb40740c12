# Finite-size scaling of the onset (issue 25, item 1): long caps for the saltating state in
# the default box (250 D, 500 grains), the cap the divergence test of claim 3 asks for
# (with the statistics study's design, 11 theta x 40 runs, its power is 0.985 at 100 s caps
# against 0.32 at 10 s: docs/statistics/README.md, "Each test with its power"; the finite-
# size report gives this design's own power), at the three theta nearest the saltating
# state's theta_50 (about 0.0152 from the search of config/sensitivity_saltating/
# defaults.yaml, whose states are made as these are), 12 seeds each: a fixed design, not a
# search. Its (theta, seed) that the search also ran are the same trajectories followed
# longer: the report counts each once. Every seed's state is made 2 s at theta = 0.03 from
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
