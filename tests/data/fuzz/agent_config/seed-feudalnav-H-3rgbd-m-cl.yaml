# Table 2, row 11: MPM H, WayNet 3 RGBD-M, worker Cl.
# navbench eval --agent feudalnav --agent-config configs/feudalnav/H-3rgbd-m-cl.yaml
mpm: H
waynet: 3rgbd-m
worker: cl
