# Issue 38: the system thickness T = 0.125 D from every start.
# The perturb scene from rest with the letter's
# c = 0.2 (perturb_probability; every perturb_period = 1 s each surface grain lifted by 1 D
# with that probability): alive at the cap of 10 s = perturbations restarted and sustained
# transport (theta_t in the letter's sense).
# The adaptive onset search (analysis/survival/onset_search.py): a coarse pass of 4 seeds on a grid
# around theta_50 from rest at this thickness (0.0854, config/sensitivity/system_thickness_*;
# grid, fine_step and target_width scaled with it: the same relative precision as at 1 D),
# then rounds of 4 runs where they decide theta_50 (at least 40 runs, at most 80).
#   make thickness    (every config/sensitivity_thickness/*.yaml, resumable)
name: perturb_T0.125
thetas: [0.06, 0.07, 0.08, 0.09, 0.1, 0.11]
scenes: [perturb]
seeds: [1, 2, 3, 4]
duration: 10.0   # s, the cap
dump: false
records: [rest]
search: {fine_step: 0.005, target_width: 0.007}
parameters:
  contact_model: normal
  system_thickness: 0.125
