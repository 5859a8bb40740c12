# Finite-size scaling of the onset (issue 25): the lowest survivors from rest at 1000 D
# followed past the 10 s cap. The small jump from rest (docs/results.md, "The onset against
# the box width") rests on the starts from rest alive at 10 s at theta = 0.010 in the 1000 D
# box (8 of 26 in rest_L1000.yaml, q~ = 0.0010 over 5 - 10 s), while of 12 saltating states
# there one lived 30 s, its flux falling to 0.0005. These eight seeds (the search's runs
# that lived to 10 s at 0.010: a seed fixes a run, so their first 10 s are those runs
# again) capped at 30 s tell whether that state lasts and what flux it keeps. The seeds are
# chosen by their outcome, so this design's own table is of survivors at 10 s only; joined
# with the search's other runs (finite_size.with_long_caps) the decay rate at 0.010 is of
# all 26 starts, 8 of them followed longer.
#   make finite-size-long LONG=long_rest_edge_L1000   (8 x up to 30 s x about 40 CPU s per
#   simulated s = at most 2.7 core-hours)
name: long_rest_edge_L1000
thetas: [0.010]
scenes: [plain]
seeds: [4, 7, 13, 14, 16, 17, 22, 26]
duration: 30.0   # s, the cap
dump: false
records: [rest]
parameters:
  contact_model: normal
  box_width: 1000.0
  n_grains: 2000
  n_released: 40   # 10 per 250 D, as the defaults: the same release per length
