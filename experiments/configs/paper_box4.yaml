# The paper's first trial (Sec. IV-B, Fig. 2): model 2 of the four boxes is the unknown
# object, turned by an operator who keeps its distinguishing face away from the robot.
# One file for every backend: `sim:` is read only in simulation, `hw:` only on the robot.
# Every key, its default and range: the Serialize of each section's struct (README.md, configs).
models: ../../assets/models/box4/models.yaml
database: ../../build/databases/box4.nbvdb   # built by `nbv train` (or `nbv run`) if missing
true_model: box2
seed: 1
duration_s: 120   # the paper's trial ran ~250 s; --set duration_s=300 for that
backend: sim

camera:
  calibration: ../../assets/calibration/bumblebee2_320x240.yaml   # BumbleBee2 at 320x240
  rate_hz: 5

ring:
  radius_m: 1.0

planner:
  kind: information_gain
  candidates: 36
  speed_mps: 0.25
  monte_carlo_samples: 100
  particles: 500
  action_cost_lambda: 0.0
  # No motion_sigma_per_sqrt_s: the tracker estimates the random walk's intensity from
  # the tracked motion (planner.adapt_motion_noise), so the operator's turn needs no guess.

training:
  views: 36

sim:
  object:
    position: [0, 0, 0]
    yaw_rad: 3.14159   # the distinguishing (+x) face looks away from the robot at the start
  robot:
    start_angle_rad: 0.0
  operator:
    policy: adversarial
    max_turn_rate_radps: 0.15

hw:
  er1_port: /dev/ttyUSB0
  metres_per_tick: 5.8351e-6
  camera_calibration: ../../assets/calibration/bumblebee2_320x240.yaml
