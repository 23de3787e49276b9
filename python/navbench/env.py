"""ImageNavEnv: navbench's image-goal episodes behind gymnasium's API
(reset -> (obs, info); step -> (obs, reward, terminated, truncated, info)),
without depending on gymnasium.

The protocol is the evaluator's (NRNS): the goal image is rendered at the
goal pose, STOP ends the episode (terminated), the 500th action without STOP
ends it too (truncated), success is STOP within 1 m of the goal (3-D), and
SPL = success * l / max(l, p). The reward is 1.0 on the successful STOP and
0.0 otherwise: NRNS's protocol defines none, and a sparse success reward
hides nothing an agent should not see. Success and SPL come in `info` when
the episode ends.
"""
from ._core import Action, ImageNavCore

ACTIONS = ("move_forward", "turn_left", "turn_right", "stop")


class ImageNavEnv:
    """Episodes of `episodes_dir` (NRNS layout) in the homes of `scenes_dir`.

    obs: rgb (H x W x 3 uint8), depth (H x W float32 meters), collided, and
    the episode's goal_rgb and goal_depth. Actions: a navbench.Action, its
    name, or its index in ACTIONS.
    """

    actions = ACTIONS

    def __init__(self, episodes_dir, scenes_dir, width=640, height=480, max_steps=500, up="y"):
        self._core = ImageNavCore(episodes_dir, scenes_dir, width, height, max_steps, up)
        self._goal = None

    @property
    def episodes(self):
        return self._core.episodes

    @property
    def episode(self):
        """The running (or last) episode."""
        return self._core.episode

    def reset(self, seed=None, options=None):
        """Starts the next episode in order, or options={"episode_index": i}.
        `seed` is accepted for the API's sake: episodes are fixed."""
        index = (options or {}).get("episode_index")
        obs, goal = self._core.reset(index)
        self._goal = goal
        return self._observation(obs), self._info()

    def step(self, action):
        if isinstance(action, int) and not isinstance(action, Action):
            if not 0 <= action < len(ACTIONS):
                raise ValueError(f"action index {action} is outside 0..{len(ACTIONS) - 1} ({', '.join(ACTIONS)})")
            action = ACTIONS[action]
        obs = self._core.step(action)
        outcome = self._core.outcome
        reward = 1.0 if outcome is not None and outcome["success"] else 0.0
        return self._observation(obs), reward, self._core.terminated, self._core.truncated, self._info()

    # Ground truth, for analysis and oracle baselines; never in an observation.
    def distance_to_goal(self):
        return self._core.distance_to_goal()

    def geodesic_to_goal(self):
        return self._core.geodesic_to_goal()

    def shortest_path_action(self):
        return self._core.shortest_path_action()

    @property
    def pose(self):
        return self._core.pose

    def _observation(self, obs):
        obs["goal_rgb"] = self._goal["rgb"]
        obs["goal_depth"] = self._goal["depth"]
        return obs

    def _info(self):
        e = self._core.episode
        info = {"episode_id": e.episode_id, "scene_id": e.scene_id, "split": e.split,
                "steps": self._core.steps, "path_length": self._core.path_length,
                "collisions": self._core.collisions, "length_shortest": e.length_shortest}
        outcome = self._core.outcome
        if outcome is not None:
            info.update(outcome)
        return info
