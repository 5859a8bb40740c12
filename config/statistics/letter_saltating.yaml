# Onset statistics (issue 12), the letter's contact law, lifetime of the saltating state:
# each of 20 seeds' state after 2 s at theta = 0.03 from rest (well above where half the
# starts from rest live, about 0.02 in the coarse scan) continued at each theta of a 0.001
# grid until transport dies or the cap of 10 s. A seed whose start run died has no
# saltating state: its records are refused with a message (analysis/survival/records.py).
#   make statistics
name: letter_saltating
thetas: [0.03]
scenes: [plain]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
duration: 2.0    # s at theta = 0.03 from rest: the saturated start states
dump: false
records: [saltating]
lifetime:
  from_theta: 0.03
  thetas: [0.01, 0.011, 0.012, 0.013, 0.014, 0.015, 0.016, 0.017, 0.018, 0.019, 0.02]
  duration: 10.0  # s, the cap
parameters:
  contact_model: letter
