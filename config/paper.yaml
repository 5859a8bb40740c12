# The full study of docs/model.md (figures), meant for a cluster:
#   snakemake --configfile config/paper.yaml --workflow-profile workflow/profiles/slurm
# A fine theta grid across the onset, the three scenes, 60 seeds per point (as the
# letter) for the settle times, continuation runs stepping theta down.
name: paper
thetas: [0.004, 0.005, 0.006, 0.007, 0.008, 0.009, 0.01, 0.011, 0.012, 0.013, 0.014, 0.016,
         0.018, 0.02, 0.025, 0.03, 0.04, 0.05, 0.07, 0.1, 0.15, 0.2]
scenes: [plain, perturb, lift]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
        21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40,
        41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60]
duration: 10.0       # s per run (runs stop early once transport dies)
dump: true
continuation:
  from_theta: 0.05
  thetas: [0.03, 0.02, 0.016, 0.013, 0.011, 0.01, 0.009, 0.008, 0.007, 0.006, 0.005, 0.004]
  duration: 5.0
strong_wind:
  u_star: 1.4
  duration: 2.0
parameters:
  dump_interval: 0.1 # s
