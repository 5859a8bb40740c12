# Variant study "viscous" (docs/results.md): the onset with one change from the defaults.
#   snakemake --directory studies/viscous --configfile config/variants/viscous.yaml \
#             --workflow-profile workflow/profiles/default
name: viscous
thetas: [0.005, 0.007, 0.008, 0.009, 0.01, 0.015, 0.02]
scenes: [plain]
seeds: [1]
duration: 2.0
dump: false
continuation:
  from_theta: 0.02
  thetas: [0.01, 0.009, 0.008, 0.007, 0.005]
  duration: 1.0
parameters:
  contact_model: viscous
