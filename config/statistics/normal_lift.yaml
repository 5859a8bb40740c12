# Onset statistics (issue 12), contact law "normal", the lift scene: started from rest as in
# normal_rest.yaml (same beds, same released grains), with the aerodynamic lift force on
# (lift_ratio C_d; docs/model.md). Claim 2 of the letter: with lift, transport survives below
# the plain scene's onset. Per theta the share alive at the cap; where half of them live is
# the lift branch's theta_50 (docs/statistics/). 20 seeds per theta, cap 10 s; the grid
# starts a few steps below where the plain starts from rest begin to live (0.012).
#   make statistics
name: normal_lift
thetas: [0.008, 0.009, 0.01, 0.011, 0.012, 0.013, 0.014]
scenes: [lift]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
duration: 10.0   # s, the cap
dump: false
records: [rest]
parameters:
  contact_model: normal
