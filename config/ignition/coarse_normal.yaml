# Ignition from rest, coarse scan (issue 12, step 1), contact law "normal": where across
# theta = 0.010-0.016 transport from rest sometimes lives and sometimes dies. Four
# independent starts per theta (bed and release both from the seed), each run until
# transport dies or the cap of 10 s.
#   snakemake --directory studies/ignition_coarse_normal \
#             --configfile config/ignition/coarse_normal.yaml --workflow-profile workflow/profiles/default
name: ignition_coarse_normal
thetas: [0.01, 0.011, 0.012, 0.013, 0.014, 0.015, 0.016]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 10.0
dump: false
parameters:
  contact_model: normal
