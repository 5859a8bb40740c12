# Onset statistics (issue 12), contact law "normal", ignition from rest: 20 independent
# starts (bed and release both from the seed) per theta on a grid of 0.001 across the band
# that the coarse scan (4 seeds, config/ignition/coarse_normal.yaml) found uncertain
# (0.014-0.016) and below it, each run until transport dies or the cap of 10 s.
# Each finished run leaves records/rest/plain/theta*/seed*.json (committed): run again, or
# on another machine, only the runs without a record are made.
#   make statistics        (every study of config/statistics/, then the tables and figures)
name: normal_rest
thetas: [0.011, 0.012, 0.013, 0.014, 0.015, 0.016, 0.017, 0.018]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
duration: 10.0   # s, the cap (issue 12: at least 10 s)
dump: false
records: [rest]
parameters:
  contact_model: normal
