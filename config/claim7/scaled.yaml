# Claim 7 (docs/results.md): grains twice as large with the same Shields number,
# density ratio and Galileo (particle Reynolds) number sqrt((s-1) g D^3)/nu: the
# viscosity goes up by 2^(3/2). Every time parameter goes up by 2^(1/2), the ratio of
# the time scales sqrt(D/g): contact time, wind relaxation time and run duration, so
# that the scaled run is the reference run in other units.
#   snakemake --directory studies/claim7_scaled --configfile config/claim7/scaled.yaml \
#             --workflow-profile workflow/profiles/default
name: claim7_scaled
thetas: [0.02, 0.05, 0.1]
scenes: [plain]
seeds: [1, 2]
duration: 2.828427   # s (2 s x 2^(1/2))
dump: false
parameters:
  diameter: 0.0004             # m (2 x 0.2 mm)
  air_viscosity: 5.28972e-05   # Pa s (1.8702e-5 x 2^(3/2))
  contact_time: 4.24264e-05    # s (3e-5 x 2^(1/2))
  wind_relaxation_time: 0.0424264  # s (0.03 x 2^(1/2))
  flux_min_time: 0.707107      # s (0.5 x 2^(1/2))
  flux_interval: 0.00141421    # s (1 ms x 2^(1/2))
  check_interval: 0.0141421    # s (10 ms x 2^(1/2))
