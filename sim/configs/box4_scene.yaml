# A simulated box4 scene for `nbv render sim/configs/box4_scene.yaml --out /tmp/scene
# --frames 30 --drive-to 1.57`: model box2 on its turntable, the adversarial operator, the
# robot driving a quarter turn round the ring. An experiment config like
# experiments/configs/paper_box4.yaml (which nbv render reads as well).
models: ../../assets/models/box4/models.yaml
true_model: box2
seed: 1
camera:
  rate_hz: 15
ring:
  radius_m: 1.0
sim:
  object:
    yaw_rad: 0.6
  robot:
    start_angle_rad: 0.0
  operator: {policy: adversarial, max_turn_rate_radps: 0.2}
