# Finite-size scaling of the onset (issue 25, item 2): the saltating state's decay below the
# threshold, in the 250 D box (n_grains = 2 L/D = 500). A saltating phase has a decay rate that
# falls with L above the threshold and one that does not depend on L below it; the searches'
# theta (0.01 and up) all lie at or above the infinite box's theta_50, 0.0089 (0.0081 -
# 0.0097) from the line in 1/L through the 125, 250 and 500 D edges (docs/finite_size.md),
# so this fixed design runs theta = 0.006, 0.007 and 0.008 at every width (below_L*.yaml),
# 12 seeds each, 10 s caps, the states made as the searches make them (2 s at theta = 0.03
# from rest). The finite-size report pools these runs into the width's decay rates only
# (theta_50 is the search's).
#   make finite-size-long LONG=below_L250   (below the threshold the states die within about
#   a second: a few core-minutes at 250 D, about half a core-hour at 1000 D)
name: below_L250
thetas: [0.03]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
duration: 2.0    # s at theta = 0.03 from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.03
  thetas: [0.006, 0.007, 0.008]
  duration: 10.0  # s, the cap (the searches')
parameters:
  contact_model: normal
