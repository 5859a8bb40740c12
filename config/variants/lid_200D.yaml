# Variant study "lid_200D" (docs/results.md): the onset with one change from the defaults.
#   snakemake --directory studies/lid_200D --configfile config/variants/lid_200D.yaml \
#             --workflow-profile workflow/profiles/default
name: lid_200D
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
  box_height: 200
