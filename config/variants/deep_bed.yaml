# Variant study "deep_bed" (docs/results.md): the onset with one change from the defaults.
#   snakemake --directory studies/deep_bed --configfile config/variants/deep_bed.yaml \
#             --workflow-profile workflow/profiles/default
name: deep_bed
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
  n_grains: 1000
