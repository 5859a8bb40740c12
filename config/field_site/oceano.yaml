# The model at a field site's grain size (issue 26, item 3): Martin & Kok's Oceano site
# (d50 = 0.40 mm; air density 1.22 kg/m^3 as in data/field_thresholds.csv) in real air: the
# air's viscosity and density as they are (the Galileo number is the site's, not the
# default grains'), only the numerical time parameters scaled by sqrt(0.4 / 0.2) = 2^(1/2)
# as in claim 7 (config/claim7/scaled.yaml; as there, the stopping thresholds settle_hold
# and settle_speed are not scaled). The Shields numbers are the site's winds
# u* = 0.25, 0.30, 0.35, 0.40, 0.45 and 0.50 m/s (theta = rho_a u*^2 / ((rho_s - rho_a) g d));
# the site's binned fluxes (data/field_fluxes.csv) span u* = 0.05 - 0.51 m/s, with flux from
# u* = 0.255 m/s. Each run from rest until its flux is known to 3 % or the cap; flux records.
#   make field-site
name: oceano
thetas: [0.00734, 0.01056, 0.01438, 0.01878, 0.02377, 0.02934]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 20.0   # s, the cap
dump: true       # the grain profiles (kept in the flux records)
records: [flux]
parameters:
  contact_model: normal
  diameter: 0.0004               # m: Oceano's d50 (data/field_fluxes.csv)
  air_density: 1.22              # kg/m^3: the site's (data/field_thresholds.csv)
  contact_time: 4.24264e-05      # s (3e-5 x 2^(1/2))
  wind_relaxation_time: 0.0424264  # s (0.03 x 2^(1/2))
  flux_interval: 0.00141421      # s (1 ms x 2^(1/2))
  check_interval: 0.0141421      # s (10 ms x 2^(1/2))
  flux_precision: 0.03
  flux_min_time: 2.82843         # s (2 s x 2^(1/2), as in config/flux_law/saturated.yaml)
