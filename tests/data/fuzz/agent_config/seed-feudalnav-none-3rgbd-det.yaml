# Table 2, row 3: MPM -, WayNet 3 RGBD, worker Det.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/none-3rgbd-det.yaml
mpm: none
waynet: 3rgbd
worker: det
