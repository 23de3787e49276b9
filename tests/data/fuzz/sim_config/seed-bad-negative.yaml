actuation_noise:
  turn_std_deg: -1
