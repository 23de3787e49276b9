# Table 2, row 4: MPM C, WayNet RGBD-M, worker Det.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/C-rgbd-m-det.yaml
mpm: C
waynet: rgbd-m
worker: det
