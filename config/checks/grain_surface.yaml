# The before/after check of the grain-surface fix (docs/results.md, "The grain surface
# offset"): the onset from rest and the flux at theta = 0.01, 0.02 and 0.1, three seeds
# (0.012-0.018: where the onset lies after the fix; the code before it was run without
# them).
#   snakemake --directory studies/grain_surface --configfile config/checks/grain_surface.yaml \
#             --workflow-profile workflow/profiles/default
name: grain_surface
thetas: [0.006, 0.007, 0.008, 0.009, 0.01, 0.012, 0.014, 0.016, 0.018, 0.02, 0.1]
scenes: [plain]
seeds: [1, 2, 3]
duration: 2.0
dump: false
