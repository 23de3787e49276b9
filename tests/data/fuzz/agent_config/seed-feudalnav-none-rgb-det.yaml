# Table 2, row 1: MPM -, WayNet RGB, worker Det.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/none-rgb-det.yaml
mpm: none
waynet: rgb
worker: det
