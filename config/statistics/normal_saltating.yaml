# Onset statistics (issue 12), contact law "normal", lifetime of the saltating state: the
# saturated state of each of 20 seeds after 2 s at theta = 0.02 from rest (alive in every
# seed of the coarse scan) continued at each theta of a 0.001 grid until transport dies or
# the cap of 10 s. The grid reaches below that of the starts from rest: the saltating state
# outlives them there, and its lifetimes there are what claim 3's fit needs.
# Each finished run leaves records/saltating/plain/theta*/seed*.json (committed).
#   make statistics
name: normal_saltating
thetas: [0.02]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
duration: 2.0    # s at theta = 0.02 from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.02
  thetas: [0.006, 0.007, 0.008, 0.009, 0.01, 0.011, 0.012, 0.013, 0.014, 0.015, 0.016]
  duration: 10.0  # s, the cap
parameters:
  contact_model: normal
