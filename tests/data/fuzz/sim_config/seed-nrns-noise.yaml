# NRNS's "w/ noise" setting, approximated with Gaussians. NRNS samples the
# actuation from Active Neural SLAM's LoCoBot mixtures (Chaplot et al., ICLR
# 2020; its released noise_models/*.pkl): a 0.25 m forward command travels
# 0.245-0.247 m (spread about 3.5 mm ahead, 2.6 mm aside), and a 10-degree
# turn turns about 11.1 degrees (spread about 0.5 degrees). The 15-degree
# turns of this protocol get the same 1.1-degree overshoot. Its pose sensor adds
# a few millimetres per step (about 2 cm on turns) to the true step, starting
# from the true previous pose, so the error does not accumulate, and reads the
# heading exactly (NRNS's utils/noisy_actions.py and sim_utils.NoisySensor).
actuation_noise:
  forward_mean_m: -0.0045
  forward_std_m: 0.0035
  lateral_mean_m: 0.002
  lateral_std_m: 0.0026
  turn_mean_deg: 1.1
  turn_std_deg: 0.5
pose_noise:
  position_std_m: 0.01
  yaw_std_deg: 0
  accumulate: false
