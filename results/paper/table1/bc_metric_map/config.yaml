agent: bc_metric_map
agent_options:
  model: $NAVBENCH_ROOT/models/bc_metric_map-cpu/model.json
  torch_threads: 1
privileged: false
uses_pose: true
episodes: $NAVBENCH_ROOT/runs/paper-data/episodes/paper-s0-n14
episodes_count: 5806
episodes_fingerprint: 4499bae06c3724d3
scenes: $NAVBENCH_ROOT/runs/paper-data/scenes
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
episode_seed: splitmix64(fnv1a64("path_type/difficulty/scene_id/episode_id"))
threads: 2
batch: 4
