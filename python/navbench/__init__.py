"""navbench from Python: the simulator, episode files, the geodesic and an
image-goal environment with a gymnasium-style API, all on navbench's C++ core.

    import navbench
    sim = navbench.Simulator("scenes/test_00.glb")
    obs = sim.reset([1.0, 0.0, 2.0], yaw_deg=90)
    obs = sim.step("move_forward")      # obs["rgb"], obs["depth"], obs["collided"]
"""
from ._core import (Action, Episode, Error, ImageNavCore, Simulator, VectorImageNavCore, geodesic,
                    load_episodes)
from .env import ImageNavEnv
from .vector_env import VectorImageNavEnv

__all__ = ["Action", "Episode", "Error", "ImageNavEnv", "Simulator", "VectorImageNavEnv", "geodesic",
           "load_episodes"]
