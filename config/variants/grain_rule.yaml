# Variant study "grain_rule" (docs/results.md): the onset with one change from the defaults.
#   snakemake --directory studies/grain_rule --configfile config/variants/grain_rule.yaml \
#             --workflow-profile workflow/profiles/default
name: grain_rule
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
  bed_rule: grain
