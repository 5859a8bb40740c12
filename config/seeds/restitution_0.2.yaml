# Seeds 2 and 3 across the onset of "restitution_0.2" (docs/results.md, claim 8): is a shift of the
# onset between variants larger than the scatter between seeds?
#   snakemake --directory studies/seeds_restitution_0.2 --configfile config/seeds/restitution_0.2.yaml \
#             --workflow-profile workflow/profiles/default
name: seeds_restitution_0.2
thetas: [0.007, 0.008, 0.009, 0.01]
scenes: [plain]
seeds: [2, 3]
duration: 2.0
dump: false
parameters:
  restitution: 0.2
