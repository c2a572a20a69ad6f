# The paper's Fig. 4: every model of the four boxes as the unknown object, several seeded
# trials each, for the information-gain planner and the three baselines.
#   nbv sweep experiments/configs/paper_sweep.yaml --trials 5 --jobs 2
models: ../../assets/models/box4/models.yaml
database: ../../build/databases/box4.nbvdb
true_model: box1          # replaced per trial by the sweep
seed: 100                 # first seed; trial s uses seed + s
duration_s: 120
stop:                     # a trial ends once it knows: some model (right or wrong) has held
  rule: identified        # P >= planner.identify_threshold for hold_s (else at duration_s);
  hold_s: 5               # --set stop.rule=duration runs every trial to the end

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
  # No motion_sigma_per_sqrt_s: the tracker estimates the random walk's intensity from
  # the tracked motion (planner.adapt_motion_noise), so the operator's turn needs no guess.

sim:
  object:
    yaw_rad: 3.14159   # the distinguishing (+x) face looks away from the robot at the start
  operator:
    policy: adversarial
    max_turn_rate_radps: 0.15
