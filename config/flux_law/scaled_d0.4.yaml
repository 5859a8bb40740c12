# Claim 7 with seeds (issue 26): grains twice as large (0.4 mm) with the same Shields
# number, density ratio and Galileo number sqrt((s-1) g D^3)/nu as the defaults' (the air's
# viscosity up by 2^(3/2)), every time parameter up by 2^(1/2) (the ratio of the time
# scales sqrt(D/g)) and every speed threshold by 2^(1/2) (of sqrt(g D)), as
# config/claim7/scaled.yaml (which left the two speeds and settle_hold as they were); 8
# seeds from rest at four theta where the default bed holds, each run until its flux is
# known to 3 % or the cap (both scaled from config/flux_law/saturated.yaml, the reference:
# the same seeds and theta). Flux records.
#   make flux-law
name: scaled_d0.4
thetas: [0.02, 0.03, 0.05, 0.1]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
duration: 28.2843   # s, the cap (20 s x 2^(1/2))
dump: false
records: [flux]
parameters:
  contact_model: normal
  diameter: 0.0004             # m (2 x 0.2 mm)
  air_viscosity: 5.28972e-05   # Pa s (1.8702e-5 x 2^(3/2))
  contact_time: 4.24264e-05    # s (3e-5 x 2^(1/2))
  wind_relaxation_time: 0.0424264  # s (0.03 x 2^(1/2))
  flux_interval: 0.00141421    # s (1 ms x 2^(1/2))
  check_interval: 0.0141421    # s (10 ms x 2^(1/2))
  settle_hold: 0.282843        # s (0.2 s x 2^(1/2))
  settle_speed: 0.0707107      # m/s (0.05 m/s x 2^(1/2), the ratio of the speeds sqrt(g D))
  bed_speed_tolerance: 1.41421e-4  # m/s (1e-4 m/s x 2^(1/2))
  flux_precision: 0.03
  flux_min_time: 2.82843       # s (2 s x 2^(1/2))
