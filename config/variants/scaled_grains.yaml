# Claim 7 (docs/results.md): grains twice as large with the same Shields number,
# density ratio and Galileo number sqrt((s-1) g D^3)/nu (viscosity x 2^(3/2)), and
# contacts on the same time scale sqrt(D/g) (contact_time x 2^(1/2)).
#   snakemake --directory studies/scaled_grains --configfile config/variants/scaled_grains.yaml
name: scaled_grains
thetas: [0.02, 0.05, 0.1]
scenes: [plain]
seeds: [1, 2]
duration: 2.0
dump: false
parameters:
  diameter: 0.0004
  air_viscosity: 5.28972e-05
  contact_time: 4.24264e-05
