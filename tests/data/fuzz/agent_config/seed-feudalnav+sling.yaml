agent_options:
  goal_every: 2
