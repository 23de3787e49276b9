agent: nrns
agent_options:
  model: $NAVBENCH_ROOT/models/nrns_noise-cpu/model.json
  torch_threads: 1
  switch_threshold: 0.550000011920929
  ghost_validity: depth
privileged: false
uses_pose: true
episodes: $NAVBENCH_ROOT/runs/medium/data/episodes/medium-s0-n14
episodes_count: 600
episodes_fingerprint: 31d4fad618a65468
scenes: $NAVBENCH_ROOT/runs/medium/data/scenes
up: y
limit_per_split: 0
protocol:
  max_steps: 500
  success_radius_m: 1
  forward_step_m: 0.25
  turn_deg: 15
  agent_height_m: 1.5
  agent_radius_m: 0.1
  camera_height_m: 1.25
  camera_width: 640
  camera_height_px: 480
  camera_hfov_deg: 120
sim_settings:
  sliding: true
  actuation_noise:
    forward_mean_m: -0.0045
    forward_std_m: 0.0035
    lateral_mean_m: 0.002
    lateral_std_m: 0.0026
    forward_yaw_mean_deg: 0
    forward_yaw_std_deg: 0
    turn_mean_deg: 1.1
    turn_std_deg: 0.5
    turn_translation_std_m: 0
  pose_noise:
    position_std_m: 0.01
    yaw_std_deg: 0
    accumulate: false
sim_label: actuation noise, pose noise
episode_seed: splitmix64(fnv1a64("path_type/difficulty/scene_id/episode_id"))
threads: 1
batch: 4
