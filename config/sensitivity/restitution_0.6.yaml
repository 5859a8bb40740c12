# Sensitivity of the onset (issue 24), one factor from the defaults: restitution = 0.6
# (the default 0.37 (claim 8: dissipation)), starts from rest, the adaptive onset search (analysis/survival/onset_search.py): the
# coarse pass below (4 seeds on a 0.002 grid across the band where the defaults' starts
# live), then rounds of 4 runs where they decide theta_50, until its 95 % interval is at
# most 0.0012 wide (at least 40 runs, at most 80).
#   make sensitivity            (every config/sensitivity/*.yaml, resumable)
name: restitution_0.6
thetas: [0.01, 0.012, 0.014, 0.016, 0.018, 0.02]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap (as the statistics studies)
dump: false
records: [rest]
search: {}     # the defaults of analysis/survival/onset_search.py
parameters:
  contact_model: normal
  restitution: 0.6
