# Seeds 2 and 3 across the onset of "defaults" (docs/results.md, claim 8): is a shift of the
# onset between variants larger than the scatter between seeds?
#   snakemake --directory studies/seeds_defaults --configfile config/seeds/defaults.yaml \
#             --workflow-profile workflow/profiles/default
name: seeds_defaults
thetas: [0.007, 0.008, 0.009, 0.01]
scenes: [plain]
seeds: [2, 3]
duration: 2.0
dump: false
parameters: {}
