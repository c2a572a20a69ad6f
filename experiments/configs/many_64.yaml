# Many objects (issue 16): 64 boxes whose faces are shared in a controlled structure
# (assets/models/many64, written by sim/tools/make_many_assets.cc 4 4 4 1 1): +x, +y and -x
# each carry one of 4 textures and the models are all 64 combinations; -y and the top are
# the same on every model. Each texture is on 16 models, so no single face names a model:
# it takes +x, +y and -x seen together. Every model as the unknown object, seeded trials,
# the information-gain planner and the three baselines, the default motion noise.
#   nbv train experiments/configs/many_64.yaml      (once; nbv run also trains when missing)
#   nbv sweep experiments/configs/many_64.yaml --trials 1 --jobs 2
# The adversarial operator turns only a distinguishing face away: these models have none,
# so it holds the object still. The other operators by --set sim.operator.policy=...
# The 16- and 256-model sets of the same generator (many16: 4 4 1 1 1, many256: 4 4 4 4 1)
# by --set models=../../assets/models/many16/models.yaml --set database=...
models: ../../assets/models/many64/models.yaml
database: ../../build/databases/many64.nbvdb
true_model: m000          # replaced per trial by the sweep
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

stop:
  rule: identified        # a trial ends 5 s after a model holds P >= 0.95

sim:
  object:
    yaw_rad: 1.5707963 # the shared -y face looks at the robot; +x and -x are edge-on, +y away
  operator:
    policy: adversarial
    max_turn_rate_radps: 0.15
