# The simulated impact threshold at Oceano's grain size (issue 26, item 3): the saltating
# state's theta_50 (half of the states alive at the 10 s cap), by the adaptive onset search
# (analysis/survival/onset_search.py), with the grains and air of config/field_site/oceano.yaml. Each
# seed's state is made 2 s x 2^(1/2) from rest at theta = 0.02934 (u* = 0.50 m/s) and
# continued at lower theta until transport dies or the cap.
#   make field-site
name: oceano_saltating
thetas: [0.02934]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 2.82843   # s at the making theta
dump: false
records: [saltating]
lifetime:
  from_theta: 0.02934
  thetas: [0.006, 0.008, 0.01, 0.012, 0.014, 0.016]
  duration: 10.0    # s, the cap (not scaled: the same physical time as the default grains')
search: {}
parameters:
  contact_model: normal
  diameter: 0.0004
  air_density: 1.22
  contact_time: 4.24264e-05
  wind_relaxation_time: 0.0424264
  flux_interval: 0.00141421
  check_interval: 0.0141421
