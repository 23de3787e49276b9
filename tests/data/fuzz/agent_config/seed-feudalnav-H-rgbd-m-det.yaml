# Table 2, row 8: MPM H, WayNet RGBD-M, worker Det.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/H-rgbd-m-det.yaml
mpm: H
waynet: rgbd-m
worker: det
