# Variant study "viscous" (docs/results.md): the onset with one change from the defaults.
#   snakemake --directory studies/viscous --configfile config/variants/viscous.yaml \
#             --workflow-profile workflow/profiles/default
# Transport from rest died at every theta up to 0.02 with viscous contacts, so this
# grid goes on to 0.1 and steps down from there.
name: viscous
thetas: [0.005, 0.007, 0.008, 0.009, 0.01, 0.015, 0.02, 0.03, 0.05, 0.1]
scenes: [plain]
seeds: [1]
duration: 2.0
dump: false
continuation:
  from_theta: 0.1
  thetas: [0.05, 0.03, 0.02, 0.015, 0.01]
  duration: 1.0
parameters:
  contact_model: viscous
