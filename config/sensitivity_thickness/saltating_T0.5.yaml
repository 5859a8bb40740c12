# Issue 38: the system thickness T = 0.5 D from every start.
# The saltating state: each seed's state after 2 s at
# theta = 0.044 (twice the onset from rest, as the defaults' control at 1 D was made at
# 0.03), continued at lower theta until transport dies or the cap of 10 s.
# The adaptive onset search (analysis/survival/onset_search.py): a coarse pass of 4 seeds on a grid
# around theta_50 from rest at this thickness (0.022, config/sensitivity/system_thickness_*;
# grid, fine_step and target_width scaled with it: the same relative precision as at 1 D),
# then rounds of 4 runs where they decide theta_50 (at least 40 runs, at most 80).
#   make thickness    (every config/sensitivity_thickness/*.yaml, resumable)
name: saltating_T0.5
thetas: [0.044]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 2.0    # s at from_theta from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.044
  thetas: [0.016, 0.018, 0.02, 0.022, 0.024, 0.026]
  duration: 10.0  # s, the cap
search: {fine_step: 0.001, target_width: 0.0018}
parameters:
  contact_model: normal
  system_thickness: 0.5
