# Issue 38: the system thickness T = 0.125 D from every start.
# The saltating state: each seed's state after 2 s at
# theta = 0.171 (twice the onset from rest, as the defaults' control at 1 D was made at
# 0.03), continued at lower theta until transport dies or the cap of 10 s.
# The adaptive onset search (analysis/survival/onset_search.py): a coarse pass of 4 seeds on a grid
# around theta_50 from rest at this thickness (0.0854, config/sensitivity/system_thickness_*;
# grid, fine_step and target_width scaled with it: the same relative precision as at 1 D),
# then rounds of 4 runs where they decide theta_50 (at least 40 runs, at most 80).
#   make thickness    (every config/sensitivity_thickness/*.yaml, resumable)
name: saltating_T0.125
thetas: [0.171]
scenes: [plain]
seeds: [1, 2, 3, 4]
duration: 2.0    # s at from_theta from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.171
  thetas: [0.06, 0.07, 0.08, 0.09, 0.1, 0.11]
  duration: 10.0  # s, the cap
search: {fine_step: 0.005, target_width: 0.007}
parameters:
  contact_model: normal
  system_thickness: 0.125
