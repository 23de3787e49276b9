"""Agents that misbehave, for the evaluator's error handling."""


class RaisesInAct:
    def reset(self, goal, seed):
        self.steps = 0

    def act(self, obs):
        self.steps += 1
        if self.steps == 3:
            raise RuntimeError("step three is broken")
        return "turn_left"


class ReturnsNonsense:
    def reset(self, goal, seed):
        pass

    def act(self, obs):
        return "fly"


class GoalShapes:
    """Stops at once, after checking what reset() and act() receive."""

    def __init__(self, width, height):
        self.shape = (height, width)

    def reset(self, goal, seed):
        assert goal["rgb"].shape == self.shape + (3,) and goal["rgb"].dtype.name == "uint8", goal["rgb"].shape
        assert goal["depth"].shape == self.shape and goal["depth"].dtype.name == "float32"
        assert isinstance(seed, int)

    def act(self, obs):
        assert obs["rgb"].shape == self.shape + (3,) and obs["depth"].shape == self.shape
        assert obs["collided"] in (True, False)
        return "stop"


class PlainActBatch:
    """act_batch as an instance method: refused (it must see every episode's agent)."""

    def reset(self, goal, seed):
        pass

    def act(self, obs):
        return "stop"

    def act_batch(self, observations):
        return ["stop" for _ in observations]


class UnknownSensor:
    """Declares a sensor navbench does not have."""

    sensors = ("depth", "sonar")

    def reset(self, goal, seed):
        pass

    def act(self, obs):
        return "stop"


class SensorsNotIterable(UnknownSensor):
    sensors = 3


class PoseAsString(UnknownSensor):
    """uses_pose must be True or False."""

    sensors = ("rgb",)
    uses_pose = "yes"
