# Issue 40, item 4: theta_50 of the saltating state of the 3D bed L_z = 4 D wide (2000
# grains, rest_Lz4.yaml): each seed's state after 2 s at theta = 0.03 (as the 2D
# defaults' control, config/sensitivity_saltating/defaults.yaml), continued at lower theta
# until transport dies or the cap of 10 s; the adaptive onset search's defaults.
#   make three-d    (every config/three_d/*.yaml, resumable)
name: saltating_Lz4
thetas: [0.03]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 2.0    # s at from_theta from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.03
  thetas: [0.006, 0.01, 0.014, 0.018, 0.022, 0.026]
  duration: 10.0  # s, the cap
search: {}
parameters:
  contact_model: normal
  dimension: 3
  box_depth: 4.0
  n_grains: 2000
