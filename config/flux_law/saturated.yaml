# The flux law with statistics (issue 26, item 1): the saturated flux from rest at ten
# Shields numbers up to the letter's strongest wind (u* = 1.4 m/s is theta about 0.45 for
# these grains), 8 seeds each, every run until its flux is known to 3 % (flux_precision,
# after flux_min_time) or the cap; each run leaves a flux record (records/flux/, committed).
# Made with the defaults as the sensitivity study (issue 24) leaves them.
#   make flux-law
name: saturated
thetas: [0.015, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3, 0.45]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
duration: 20.0   # s, the cap: near the onset the flux is intermittent and slow to know
dump: true   # the grain profiles of claims 5 and 6 (each flux record keeps them; dumps are not kept)
records: [flux]
parameters:
  contact_model: normal
  flux_precision: 0.03   # the issue's 3 %
  flux_min_time: 2.0     # s: past the transient from rest (about 1 s at theta = 0.02)
