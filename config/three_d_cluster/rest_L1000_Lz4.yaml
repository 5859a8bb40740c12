# Issue 40, item 5: a 1000 D box in 3D, for a cluster: does the 3D onset move with the box
# length as the 2D one does (docs/finite_size.md)? theta_50 from rest of L_x = 1000 D,
# L_z = 4 D (8000 grains, as deep as config/three_d/rest_Lz4.yaml). Cost as
# config/three_d_cluster/rest_Lz16.yaml (the same 8000 grains): about 420 CPU s per
# simulated second, 20 - 65 CPU hours for the search. With the SLURM profile:
#   python -m saltation.analysis.survival.onset_search run config/three_d_cluster/rest_L1000_Lz4.yaml \
#       --profile workflow/profiles/slurm --cores 24
name: rest_L1000_Lz4
thetas: [0.006, 0.009, 0.012, 0.015, 0.018, 0.021]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap
dump: false
records: [rest]
search: {}
parameters:
  contact_model: normal
  dimension: 3
  box_depth: 4.0
  box_width: 1000.0
  n_grains: 8000
