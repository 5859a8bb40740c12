# Seeds 2 and 3 across the onset of "schiller_naumann" (docs/results.md, claim 8): is a shift of the
# onset between variants larger than the scatter between seeds?
#   snakemake --directory studies/seeds_schiller_naumann --configfile config/seeds/schiller_naumann.yaml \
#             --workflow-profile workflow/profiles/default
name: seeds_schiller_naumann
thetas: [0.007, 0.008, 0.009, 0.01]
scenes: [plain]
seeds: [2, 3]
duration: 2.0
dump: false
parameters:
  drag_law: schiller_naumann
