# Fig. 4 on a model set no one tuned on (assets/models/varied4, issue 11): four boxes of
# 0.36 x 0.24 x 0.30 m with procedural photographic-looking textures, the distinguishing
# face on -y (not box4's +x). Every model as the unknown object, several seeded trials
# each, for the information-gain planner and the three baselines, with the default motion
# noise (no planner.motion_sigma_per_sqrt_s: the point is that the defaults must work).
#   nbv sweep experiments/configs/varied4_sweep.yaml --trials 5 --jobs 2
# With the other operators (any config key can be overridden in every trial):
#   nbv sweep experiments/configs/varied4_sweep.yaml --trials 5 --jobs 2 --set sim.operator.policy=static
#   nbv sweep experiments/configs/varied4_sweep.yaml --trials 5 --jobs 2 --set sim.operator.policy=random_walk
# One trial: nbv run experiments/configs/varied4_sweep.yaml --set true_model=rust --out DIR
models: ../../assets/models/varied4/models.yaml
database: ../../build/databases/varied4.nbvdb
true_model: moss          # replaced per trial by the sweep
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
    yaw_rad: -1.5708   # the distinguishing (-y) face looks away from the robot at the start
  operator:
    policy: adversarial
    max_turn_rate_radps: 0.15
