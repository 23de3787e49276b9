# Table 2, row 7: MPM A, WayNet 3 RGBD-M, worker Det.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/A-3rgbd-m-det.yaml
mpm: A
waynet: 3rgbd-m
worker: det
