"""Agents that declare what they read (class attributes `sensors` and
`uses_pose`): each stops at once, after writing what reset() and act()
received to the file `record`, one JSON line per call."""
import json


def _seen(value):
    """A JSON form of one entry of the goal or an observation."""
    if value is None or isinstance(value, (bool, dict)):
        return value
    return [list(value.shape), value.dtype.name]  # an image


class Recorder:
    """Declares nothing: both sensors, no pose."""

    def __init__(self, record):
        self.record = record

    def _write(self, call, entries):
        with open(self.record, "a") as f:
            f.write(json.dumps({"call": call, **{k: _seen(v) for k, v in entries.items()}}) + "\n")

    def reset(self, goal, seed):
        self._write("reset", goal)

    def act(self, obs):
        self._write("act", obs)
        return "stop"


class Blind(Recorder):
    sensors = ()


class DepthOnly(Recorder):
    sensors = ("depth",)


class BlindWithPose(Recorder):
    sensors = []
    uses_pose = True
