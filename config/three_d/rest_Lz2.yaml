# Issue 40, item 4: which thickness T a 2D slice stands for. theta_50 from rest of a 3D bed
# L_x = 250 D long and L_z = 2 D wide (dimension 3), as deep in grain layers as the 2D
# default bed (2 grains per D^2 of bed area: 1000 grains), with the adaptive onset search
# (analysis/survival/onset_search.py, its defaults: the coarse pass below on a 0.004 grid,
# then rounds where they decide, to an interval 0.0012 wide; 40 - 80 runs). The 2D T with
# the same theta_50 is read off the thickness searches of docs/sensitivity.md.
#   make three-d    (every config/three_d/*.yaml, resumable)
name: rest_Lz2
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
  box_depth: 2.0
  n_grains: 1000
