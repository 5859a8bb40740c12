# Claim 7 (docs/results.md), the reference: default grains (D = 0.2 mm) at the
# theta and seeds of config/claim7/scaled.yaml.
#   snakemake --directory studies/claim7_reference --configfile config/claim7/reference.yaml \
#             --workflow-profile workflow/profiles/default
# or `make claim7` (both studies and the table of docs/claim7.md).
name: claim7_reference
thetas: [0.02, 0.05, 0.1]
scenes: [plain]
seeds: [1, 2]
duration: 2.0        # s
dump: false
