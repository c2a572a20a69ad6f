# Fig. 4 on a model set where no single face names a model (assets/models/pairs4, issue
# 11): +x is texture A or B, +y is C or D, the models are the four pairs; -x, -y and the
# top are shared. A model is known only once both +x and +y have been seen, so greedy
# (the most likely model's distinguishing view) is compared with information gain where
# one view does not settle it. Default motion noise (no planner.motion_sigma_per_sqrt_s).
#   nbv sweep experiments/configs/pairs4_sweep.yaml --trials 5 --jobs 2
# With the other operators (any config key can be overridden in every trial):
#   nbv sweep experiments/configs/pairs4_sweep.yaml --trials 5 --jobs 2 --set sim.operator.policy=static
#   nbv sweep experiments/configs/pairs4_sweep.yaml --trials 5 --jobs 2 --set sim.operator.policy=random_walk
# The models have no distinguishing_normal, and the adversarial operator turns only a
# distinguishing face away: here it has nothing to hide and holds the object still, so
# its trials are static trials that start with +x and +y facing away from the robot.
# summary.json's first_distinguishing_view_s and max_deviation_before_distinguishing_view
# are null for the same reason.
models: ../../assets/models/pairs4/models.yaml
database: ../../build/databases/pairs4.nbvdb
true_model: pair_ac       # replaced per trial by the sweep
seed: 100                 # first seed; trial s uses seed + s
duration_s: 120

camera:
  calibration: ../../assets/calibration/bumblebee2_320x240.yaml
  rate_hz: 5

ring:
  radius_m: 1.0

planner:
  kind: information_gain  # replaced per trial by the sweep
  compare: [information_gain, random, fixed_sweep, greedy]
  candidates: 36
  monte_carlo_samples: 100
  particles: 500

sim:
  object:
    yaw_rad: 2.35619   # the +x/+y edge points away from the robot: it sees -x and -y first
  operator:
    policy: adversarial
    max_turn_rate_radps: 0.15
