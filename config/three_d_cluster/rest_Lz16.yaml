# Issue 40, item 5: the widest 3D box of the thickness question, for a cluster. theta_50
# from rest of a 3D bed L_x = 250 D, L_z = 16 D (8000 grains: 2 per D^2 of bed area, as
# config/three_d/). Cost, from docs/benchmarks/three_d.md (about 105 CPU s per simulated
# second at L_z = 4 D, 2000 grains, growing with the grains): about 420 CPU s per
# simulated second here, up to 70 CPU minutes per 10 s run, and about 16 x 4 = 64 times a
# 2D search's 0.3 - 1.0 CPU hours for the search: 20 - 65 CPU hours, 40 - 80 runs of at
# most 1.2 h each (within the slurm profile's 4 h per job). Run it with the SLURM profile,
# as many runs at once as a round asks for (4 - 24):
#   python -m saltation.analysis.survival.onset_search run config/three_d_cluster/rest_Lz16.yaml \
#       --profile workflow/profiles/slurm --cores 24
name: rest_Lz16
thetas: [0.008, 0.012, 0.016, 0.02, 0.024, 0.028]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap (as the 2D searches)
dump: false
records: [rest]
search: {}
parameters:
  contact_model: normal
  dimension: 3
  box_depth: 16.0
  n_grains: 8000
