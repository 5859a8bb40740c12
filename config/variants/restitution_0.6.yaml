# Variant study "restitution_0.6" (docs/results.md): the onset with one change from the defaults.
#   snakemake --directory studies/restitution_0.6 --configfile config/variants/restitution_0.6.yaml \
#             --workflow-profile workflow/profiles/default
name: restitution_0.6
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
  restitution: 0.6
