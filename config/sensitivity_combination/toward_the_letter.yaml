# What sets the onset (issue 24, item 6): the choices that each raised theta_50 from rest
# beyond or near its uncertainty, all at once, to see how far a plausible combination goes
# toward the letter's theta_c = 0.048 (docs/results.md, "Why our onset is not the letter's"):
# no grains released at wind-on (n_released 0: +0.0028 from 51 runs), softer contacts
# (contact_time 1e-4 s: +0.0018) and more dissipative collisions (restitution 0.2:
# +0.0006). Starts from rest, the adaptive onset search; its coarse pass spans the band
# above the single factors' onsets.
#   make sensitivity
name: toward_the_letter
thetas: [0.014, 0.017, 0.02, 0.023, 0.026, 0.029]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap (as the statistics studies)
dump: false
records: [rest]
search: {}
parameters:
  contact_model: normal
  n_released: 0
  contact_time: 1.0e-4
  restitution: 0.2
