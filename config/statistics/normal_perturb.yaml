# Onset statistics (issue 12), contact law "normal", the perturb scene: below the band
# where starts from rest live, how often does a perturbation of a bed at rest (every
# perturb_period = 1 s, each surface grain lifted by 1 D with probability 0.2; docs/model.md)
# restart transport that lives a full period on its own? Per theta the share of such
# perturbations, and theta_t where half of them do (docs/statistics/). Runs stop once
# transport has died for settle_hold plus one period, or at the cap of 5 s: the outcome of a
# perturbation needs only the period after it.
#   make statistics
name: normal_perturb
thetas: [0.008, 0.009, 0.01, 0.011, 0.012, 0.013, 0.014]
scenes: [perturb]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
duration: 5.0    # s
dump: false
records: [rest]
parameters:
  contact_model: normal
