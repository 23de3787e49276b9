"""A Python agent for `navbench eval --agent py:random_agent:RandomAgent`:
forward mostly, a turn now and then, STOP with a small chance; seeded per
episode, so reruns and thread counts give the same records."""
import random


class RandomAgent:
    def __init__(self, stop_probability=0.01, forward_probability=0.7):
        self.stop_probability = stop_probability
        self.forward_probability = forward_probability

    def reset(self, goal, seed):
        self.rng = random.Random(seed)  # goal["rgb"], goal["depth"]: the goal image

    def act(self, obs):  # obs["rgb"], obs["depth"], obs["collided"]
        u = self.rng.random()
        if u < self.stop_probability:
            return "stop"
        if u < self.stop_probability + self.forward_probability and not obs["collided"]:
            return "move_forward"
        return self.rng.choice(["turn_left", "turn_right"])


class BatchedRandomAgent(RandomAgent):
    """The same policy through act_batch: one call for a worker's episodes."""

    @staticmethod
    def act_batch(agents, observations):
        return [agent.act(obs) for agent, obs in zip(agents, observations)]
