"""navbench.VectorImageNavEnv: batched shapes, the reward against the
geodesic, autoreset, bad actions, and the PPO example (a few hundred steps
in train homes)."""
import importlib.util
import math
import pathlib

import numpy as np
import pytest

import navbench


def make(train_data, **kw):
    return navbench.VectorImageNavEnv(train_data["episodes"], train_data["scenes"], **kw)


def test_batched_observations_have_the_documented_shapes(train_data):
    env = make(train_data, num_envs=3, threads=2, width=64, height=48)
    obs, info = env.reset()
    assert obs["rgb"].shape == (3, 48, 64, 3) and obs["rgb"].dtype == np.uint8
    assert obs["depth"].shape == (3, 48, 64) and obs["depth"].dtype == np.float32
    assert obs["goal_rgb"].shape == (3, 48, 64, 3) and obs["goal_depth"].shape == (3, 48, 64)
    assert obs["collided"].shape == (3,)
    obs, reward, terminated, truncated, info = env.step([0, 1, 2])
    assert reward.shape == (3,) and reward.dtype == np.float32
    assert terminated.shape == truncated.shape == (3,)
    assert set(info) >= {"success", "spl", "distance_to_goal", "episode_return", "episode_steps", "episode_index"}
    assert obs["depth"].max() > 0.0, "the homes are rendered"


def test_reward_is_the_geodesic_progress_and_stop_resets(train_data):
    env = make(train_data, num_envs=2, threads=1, width=32, height=32)
    env.reset()
    for _ in range(5):
        before = [env.geodesic_to_goal(i) for i in range(2)]
        _, reward, terminated, truncated, _ = env.step([0, 1])
        after = [env.geodesic_to_goal(i) for i in range(2)]
        for i in range(2):
            assert not (terminated[i] or truncated[i])
            assert reward[i] == pytest.approx(-(after[i] - before[i]) - 1e-4, abs=1e-5)
    assert reward[1] == pytest.approx(-1e-4), "a turn makes no progress"
    _, reward, terminated, truncated, info = env.step([3, 3])
    assert terminated.all() and not truncated.any()
    assert (info["episode_steps"] == 6).all()
    for i in range(2):
        if not info["success"][i]:
            assert reward[i] == pytest.approx(-1e-4, abs=1e-5)
    # The next episodes already run: STOP again ends them after one step.
    _, _, terminated, _, info = env.step([3, 3])
    assert terminated.all() and (info["episode_steps"] == 1).all()


def test_bad_actions_are_named_errors(train_data):
    env = make(train_data, num_envs=2, width=32, height=32)
    env.reset()
    with pytest.raises(ValueError, match="expected 2 actions"):
        env.step([0])
    with pytest.raises(navbench.Error, match="outside 0..3"):
        env.step([0, 7])
    with pytest.raises(navbench.Error, match="threads"):
        make(train_data, num_envs=2, threads=3)


def test_native_loop_reports_a_rate(train_data):
    env = make(train_data, num_envs=2, threads=2, width=32, height=32)
    env.reset()
    assert env.native_steps_per_second(200) > 0


def test_ppo_example_runs_and_its_returns_are_finite(train_data):
    torch = pytest.importorskip("torch")
    path = pathlib.Path(__file__).resolve().parents[1] / "examples" / "ppo_minimal.py"
    spec = importlib.util.spec_from_file_location("ppo_minimal", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    torch.set_num_threads(1)
    result = example.train(train_data["episodes"], train_data["scenes"], steps=384, envs=4, threads=2, size=32,
                           rollout=32, log=lambda line: None)
    assert result["steps"] == 384
    assert math.isfinite(result["loss"])
    assert all(math.isfinite(r) for r in result["episode_returns"])
