# Lifetime of the saltating state, coarse (issue 12, step 2), the normal contact law: the
# saturated state of each seed after 2 s at theta = 0.02 from rest, continued at each
# theta below until transport dies or the cap of 10 s.
#   snakemake --directory studies/lifetime_coarse_normal \
#             --configfile config/ignition/lifetime_normal.yaml --workflow-profile workflow/profiles/default
name: lifetime_coarse_normal
thetas: [0.02]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 2.0
dump: false
lifetime:
  from_theta: 0.02
  thetas: [0.006, 0.008, 0.01, 0.012]
  duration: 10.0
