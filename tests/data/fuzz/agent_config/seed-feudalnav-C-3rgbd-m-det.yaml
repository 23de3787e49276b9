# Table 2, row 5: MPM C, WayNet 3 RGBD-M, worker Det.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/C-3rgbd-m-det.yaml
mpm: C
waynet: 3rgbd-m
worker: det
