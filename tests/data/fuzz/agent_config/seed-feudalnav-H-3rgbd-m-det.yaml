# Table 2, row 9: MPM H, WayNet 3 RGBD-M, worker Det.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/H-3rgbd-m-det.yaml
mpm: H
waynet: 3rgbd-m
worker: det
