# Onset statistics (issue 12), the letter's contact law (both grains of a pair get the same
# acceleration; plugin only), ignition from rest: as normal_rest.yaml on the band the coarse
# scan (config/ignition/coarse_letter.yaml) points to: every start died up to 0.016, two of
# four lived at 0.02; 0.015 added once 0.017 showed live runs (the bracket below the
# first survivors). 20 seeds per theta, cap 10 s.
#   make statistics
name: letter_rest
thetas: [0.015, 0.016, 0.017, 0.018, 0.019, 0.02, 0.021, 0.022, 0.023, 0.024]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
duration: 10.0   # s, the cap
dump: false
records: [rest]
parameters:
  contact_model: letter
