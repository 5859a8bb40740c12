# Finite-size scaling of the onset (issue 25): box width L = 125 D with n_grains = 2 L/D = 250,
# the lifetime of the saltating state (each seed's state after 2 s at theta = 0.03 from rest,
# continued at lower theta until transport dies or the cap), placed by the adaptive onset
# search. The 250 D point is config/sensitivity_saltating/defaults.yaml.
#   make finite-size
name: saltating_L125
thetas: [0.03]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 2.0    # s at theta = 0.03 from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.03
  thetas: [0.01, 0.012, 0.014, 0.016, 0.018, 0.02]
  duration: 10.0  # s, the cap
search: {}
parameters:
  contact_model: normal
  box_width: 125.0
  n_grains: 250
  n_released: 5   # 10 per 250 D, as the defaults: the same release per length
