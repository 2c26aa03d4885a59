samples: 1000
horizon: 50
dt_s: 0.02
threads: 2
temperature: 0.7
step_size: 0.5
discount: 0.98
noise_std_rad_s2: [0.8, 0.8, 0.8, 0.8, 0.8, 0.8, 0.8]
noise_correlation: 0.6
wide_noise_every: 4
wide_noise_scale: 2.0
safety_margin_m: 0.05
joint_limit_margin_rad: 0.05
velocity_limit_fraction: 0.9
acceleration_limit_fraction: 1.0
scoring: cosmik
seed: 1
max_scene_capsules: 64
max_scene_spheres: 32
max_scene_boxes: 16
weights:
  goal_position: 200
  goal_rotation: 20
  terminal_goal_position: 1000
  terminal_goal_rotation: 100
  joint_position: 0
  joint_velocity: 0.2
  terminal_joint_velocity: 2
  control: 0.002
  collision: 1000
  joint_limit: 1000
cat:
  p_max_collision: 0.5
  p_max_limits: 0.5
  tau_c: 0.95
  tau_b: 0.95
  epsilon: 1.0e-6
  c_max_floor: 1.0e-4
