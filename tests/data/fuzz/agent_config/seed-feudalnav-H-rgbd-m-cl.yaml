# Table 2, row 10: MPM H, WayNet RGBD-M, worker Cl (the paper's full agent, the default).
# navbench eval --agent feudalnav --agent-config configs/feudalnav/H-rgbd-m-cl.yaml
mpm: H
waynet: rgbd-m
worker: cl
