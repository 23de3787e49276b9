# Table 2, row 2: MPM -, WayNet RGBD, worker Det.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/none-rgbd-det.yaml
mpm: none
waynet: rgbd
worker: det
