"""ImageNavEnv follows the evaluator's protocol: the oracle's walk through it
scores exactly what the C++ evaluator records for the oracle agent."""
import json
import subprocess

import pytest

import navbench


def oracle_records(cli, data, out):
    subprocess.run([str(cli), "eval", "--agent", "oracle", "--episodes", str(data["episodes"]), "--scenes",
                    str(data["scenes"]), "--limit", "1", "--threads", "1", "--width", "32", "--height", "24",
                    "--progress", "quiet", "--out", str(out)], check=True, capture_output=True)
    records = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines() if line.strip()]
    return {(r["path_type"], r["difficulty"], r["episode_id"]): r for r in records}


def test_the_oracle_walk_scores_as_the_evaluator_records_it(cli, data, tmp_path):
    records = oracle_records(cli, data, tmp_path / "oracle")
    env = navbench.ImageNavEnv(data["episodes"], data["scenes"], width=32, height=24)
    checked = 0
    for index, episode in enumerate(env.episodes):
        key = (episode.path_type, episode.difficulty, episode.episode_id)
        if key not in records:
            continue
        obs, info = env.reset(options={"episode_index": index})
        assert obs["goal_rgb"].shape == (24, 32, 3) and info["steps"] == 0
        while True:  # the oracle agent's rule: STOP within 1 m, else the follower
            action = "stop" if env.distance_to_goal() <= 1.0 else env.shortest_path_action()
            obs, reward, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        r = records[key]
        assert info["success"] == r["success"] and reward == (1.0 if r["success"] else 0.0)
        assert info["spl"] == r["spl"]
        assert info["steps"] == r["steps"]
        assert info["path_length"] == r["path_length"]
        assert info["distance_to_goal"] == r["final_distance_to_goal"]
        assert info["termination"] == r["termination"]
        checked += 1
    assert checked == len(records) == 6


def test_episodes_end_on_stop_or_after_max_steps(data):
    env = navbench.ImageNavEnv(data["episodes"], data["scenes"], width=32, height=24, max_steps=5)
    env.reset()
    for k in range(5):
        obs, reward, terminated, truncated, info = env.step(navbench.Action.TURN_LEFT)
        assert terminated is False and truncated == (k == 4)
    assert info["termination"] == "timeout" and info["success"] is False and info["spl"] == 0.0
    with pytest.raises(navbench.Error, match="reset"):
        env.step("move_forward")
    obs, info = env.reset()  # the next episode in order
    assert info["episode_id"] == env.episodes[1].episode_id
    obs, reward, terminated, truncated, info = env.step(3)  # STOP by index, far from the goal
    assert terminated and not truncated and info["termination"] == "stopped_far" and reward == 0.0
    with pytest.raises(ValueError, match="0..3"):
        env.reset()
        env.step(7)


def test_bad_datasets_are_clear_errors(data, tmp_path):
    with pytest.raises(navbench.Error, match="missing_dir"):
        navbench.ImageNavEnv(tmp_path / "missing_dir", data["scenes"])
    env = navbench.ImageNavEnv(data["episodes"], data["scenes"], width=32, height=24)
    with pytest.raises(navbench.Error, match="out of range"):
        env.reset(options={"episode_index": len(env.episodes)})
