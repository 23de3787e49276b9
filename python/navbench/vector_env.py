"""VectorImageNavEnv: B image-goal environments stepped in C++ threads with
the GIL released, behind gymnasium's vector API (without depending on
gymnasium), for reinforcement learning from Python.

    env = navbench.VectorImageNavEnv("episodes/train", "scenes", num_envs=8, threads=2)
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step(actions)   # actions: B ints

Observations are batched numpy arrays: rgb (B x H x W x 3 uint8), depth
(B x H x W float32 meters), goal_rgb, goal_depth and collided (B bool).
Actions index ACTIONS (0 forward, 1 left, 2 right, 3 stop).

The reward is `train ddppo`'s, computed in C++ (Habitat's ImageNav):
-(change of the geodesic to the goal) - slack each step, plus
success_reward when STOP ends the episode within 1 m of the goal. STOP ends
an episode (terminated), the max_steps-th action too (truncated).

Autoreset happens in the same step (as gymnasium 0.29's vector envs): where
terminated or truncated is set, the observation is already the next
episode's first, and info's success, spl, distance_to_goal, episode_return,
episode_steps and episode_index describe the episode that ended (they are
zero elsewhere). Episodes are drawn at random (seeded) from the dataset;
each env runs episodes_per_scene of them in one home before it moves on.
"""
import numpy as np

from ._core import VectorImageNavCore

ACTIONS = ("move_forward", "turn_left", "turn_right", "stop")


class VectorImageNavEnv:
    actions = ACTIONS

    def __init__(self, episodes_dir, scenes_dir, num_envs=4, threads=1, width=128, height=128, hfov_deg=120.0,
                 max_steps=500, seed=0, episodes_per_scene=8, slack=1e-4, success_reward=2.5, up="y"):
        self.num_envs = num_envs
        self._args = (str(episodes_dir), str(scenes_dir), num_envs, threads, width, height, hfov_deg, max_steps)
        self._rest = (episodes_per_scene, slack, success_reward, up)
        self._core = VectorImageNavCore(*self._args, seed, *self._rest)

    def reset(self, seed=None, options=None):
        """Starts a fresh episode in every env; a seed restarts the episode
        draws (and actuation noise) from that seed."""
        if seed is not None:
            self._core = VectorImageNavCore(*self._args, int(seed), *self._rest)
        return self._core.reset(), {}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.int64).reshape(-1)
        if actions.shape[0] != self.num_envs:
            raise ValueError(f"expected {self.num_envs} actions, got {actions.shape[0]}")
        obs, reward, terminated, truncated, info = self._core.step(actions)
        return obs, reward, terminated, truncated, info

    def episode(self, i):
        """Env i's running episode (a navbench.Episode)."""
        return self._core.episode(i)

    def geodesic_to_goal(self, i):
        """Ground truth for analysis: env i's walking distance to its goal."""
        return self._core.geodesic_to_goal(i)

    def close(self):
        self._core = None

    def native_steps_per_second(self, steps=2000, seed=1):
        """The same envs stepped with random actions by a C++ loop: what the
        Python-driven figure is compared with (python3 -m navbench.bench --vector)."""
        return self._core.random_steps_per_second(steps, seed)
