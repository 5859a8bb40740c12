# The study behind docs/results.md, sized for the 2-core development machine (one seed;
# config/paper.yaml holds the full counts for a cluster):
#   snakemake --directory studies/onset --configfile config/onset.yaml \
#             --workflow-profile workflow/profiles/default
name: onset
thetas: [0.004, 0.005, 0.006, 0.007, 0.008, 0.01, 0.015, 0.02, 0.05, 0.1]
scenes: [plain, perturb, lift]
seeds: [1]
duration: 2.0
dump: true
continuation:
  from_theta: 0.02
  thetas: [0.015, 0.01, 0.008, 0.007, 0.006, 0.005, 0.004]
  duration: 1.0
strong_wind:
  u_star: 1.4
  duration: 0.5
parameters:
  dump_interval: 0.1
