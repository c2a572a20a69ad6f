# Fig. 4 on a shape that is not a box (assets/models/prisms4, issue 16): four hexagonal
# prisms, sides 0.18 m wide at 120 degrees, five sides and the top shared, the side facing
# +x distinct (box4's structure on another mesh assimp reads). Every model as the unknown
# object, seeded trials, the information-gain planner and the three baselines, the
# default motion noise.
#   nbv sweep experiments/configs/prisms4_sweep.yaml --trials 5 --jobs 2
# With the other operators: --set sim.operator.policy=static (or random_walk).
# One trial: nbv run experiments/configs/prisms4_sweep.yaml --set true_model=hex_green --out DIR
models: ../../assets/models/prisms4/models.yaml
database: ../../build/databases/prisms4.nbvdb
true_model: hex_blue      # replaced per trial by the sweep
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
    yaw_rad: 3.14159265 # the distinguishing (+x) side looks away from the robot at the start
  operator:
    policy: adversarial
    max_turn_rate_radps: 0.15
