# Finite-size scaling of the onset (issue 25): is the 10 s survivors' flux from rest steady?
# At 1000 D and theta = 0.011 the starts from rest that live to the 10 s cap (rest_L1000.yaml)
# carry q~ = 0.0012 over 5 - 10 s, still falling from 0.0015 over 0.5 - 2 s
# (python -m saltation.analysis.reports.flux_windows studies/finite_size/rest_L1000), while the
# saltating state (long_L1000.yaml) carries 0.0010 over its whole 30 s. The same starts
# (seeds 1 - 8 of rest_L1000's runs at 0.011: a seed fixes a run, so their first 10 s are
# those runs again) capped at 30 s tell whether the flux from rest falls to the saltating
# state's (a transient) or stays above it (a flux that depends on the start). A fixed design
# from rest: its runs join the 1000 D box's decay rates from rest (in place of the 10 s runs
# they continue), and their survivors' flux over 15 - 30 s that at the infinite box's
# threshold (docs/finite_size.md).
#   make finite-size-long LONG=long_rest_L1000   (6 of the 8 live at 10 s: 6 x 30 s x about
#   40 CPU s per simulated s = 2 core-hours; the 2 that die within 0.2 s cost nothing)
name: long_rest_L1000
thetas: [0.011]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
duration: 30.0   # s, the cap
dump: false
records: [rest]
parameters:
  contact_model: normal
  box_width: 1000.0
  n_grains: 2000
  n_released: 40   # 10 per 250 D, as the defaults: the same release per length
