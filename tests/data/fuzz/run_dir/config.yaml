agent: random
agent_options:
  seed: 0
privileged: false
episodes: /work/main/build/tests/eval_quick_data/episodes/quick-s0-n3
episodes_count: 6
episodes_fingerprint: 67ef40c986b0e221
scenes: /work/main/build/tests/eval_quick_data/scenes
up: y
limit_per_split: 1
protocol:
  max_steps: 500
  success_radius_m: 1
  forward_step_m: 0.25
  turn_deg: 15
  agent_height_m: 1.5
  agent_radius_m: 0.1
  camera_height_m: 1.25
  camera_width: 64
  camera_height_px: 48
  camera_hfov_deg: 120
episode_seed: splitmix64(fnv1a64("path_type/difficulty/scene_id/episode_id"))
threads: 2
batch: 1
