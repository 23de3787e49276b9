# Table 1's rows for `navbench reproduce` (--table 1), in this order: any
# registered agent, "<agent>+sling" (SLING's last mile around it) or
# py:module:Class. A learned agent added to navbench adds its row here.
agents:
  - random
  - oracle
  - feudalnav
  - bc_gru
  - bc_metric_map
  - nrns
  - ddppo
  - feudalnav+sling
  - bc_gru+sling
  - nrns+sling
