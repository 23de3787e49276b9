# Actuation noise of Habitat-Sim's PyRobotNoisyActuation, robot LoCoBot,
# controller ILQR, noise_multiplier 1 (its defaults; habitat-sim
# habitat_sim/agent/controls/pyrobot_noisy_controls.py, parameters from
# PyRobot). Habitat stores variances; these are their square roots. Means of
# a few millimetres on a turn's translation are left out.
actuation_noise:
  forward_mean_m: 0.014
  forward_std_m: 0.0775
  lateral_mean_m: 0.009
  lateral_std_m: 0.0707
  forward_yaw_mean_deg: 0.458
  forward_yaw_std_deg: 3.62
  turn_mean_deg: 1.318
  turn_std_deg: 6.27
  turn_translation_std_m: 0.05
