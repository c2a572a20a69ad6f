# A simulated box4 scene for `nbv render sim/configs/box4_scene.yaml --out /tmp/scene
# --frames 30`: model box2 on its turntable, the adversarial operator, the robot driving
# a quarter turn round the ring.
sim:
  model_set: ../../assets/models/box4/models.yaml
  true_model: box2
  seed: 1
  ring_radius: 1.0
  robot_start_angle: 0.0
  object_yaw: 0.6
  operator: {policy: adversarial, max_turn_rate: 0.2}
render:
  action: {target_angle: 1.57, speed: 0.3}
