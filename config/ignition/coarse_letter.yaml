# Ignition from rest, coarse scan (issue 12, step 1), contact law "letter": where across
# theta = 0.006-0.02 (wider than for the normal law: this law's onset is not known yet)
# transport from rest sometimes lives and sometimes dies. Four independent starts per
# theta (bed and release both from the seed), each run until transport dies or the cap
# of 10 s.
#   snakemake --directory studies/ignition_coarse_letter \
#             --configfile config/ignition/coarse_letter.yaml --workflow-profile workflow/profiles/default
name: ignition_coarse_letter
thetas: [0.006, 0.008, 0.01, 0.012, 0.014, 0.016, 0.02]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 10.0
dump: false
parameters:
  contact_model: letter
