# Table 2, row 6: MPM A, WayNet RGBD-M, worker Det.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/A-rgbd-m-det.yaml
mpm: A
waynet: rgbd-m
worker: det
