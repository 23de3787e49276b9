"""Paths the suite needs, handed over by ctest: the navbench CLI and the
quick evaluation data (scenes and episodes) of the eval_quick fixture."""
import os
import pathlib

import pytest


def _path(name):
    value = os.environ.get(name)
    if not value:
        pytest.skip(f"{name} is not set (run the Python tests through ctest)")
    return pathlib.Path(value)


@pytest.fixture(scope="session")
def cli():
    return _path("NAVBENCH_CLI")


@pytest.fixture(scope="session")
def data():
    root = _path("NAVBENCH_EVAL_DATA")
    episodes = sorted((root / "episodes").iterdir())[0]
    return {"episodes": episodes, "scenes": root / "scenes"}


@pytest.fixture(scope="session")
def train_data():
    """Image-goal episodes in train homes (the demos_quick fixture): what
    anything that trains may use; the test homes are for evaluation only."""
    root = _path("NAVBENCH_DEMOS_DATA")
    return {"episodes": root / "rl", "scenes": root / "homes"}
