"""Python agents through the C++ evaluator (`navbench eval --agent
py:module:Class`): the same records for any threads and batch, options as
keyword arguments, act_batch, resume, declared sensors and pose, and errors
that name their cause."""
import json
import math
import os
import pathlib
import subprocess

HERE = pathlib.Path(__file__).resolve().parent
EXAMPLES = HERE.parent / "examples"


def run_eval(cli, data, out, agent, *extra, check=True):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(EXAMPLES), str(HERE), os.environ.get("PYTHONPATH", "")]))
    p = subprocess.run([str(cli), "eval", "--agent", agent, "--episodes", str(data["episodes"]), "--scenes",
                        str(data["scenes"]), "--limit", "2", "--width", "32", "--height", "24", "--progress", "quiet",
                        "--out", str(out), *extra], env=env, capture_output=True, text=True)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def records(out):
    rows = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines() if line.strip()]
    for r in rows:
        r.pop("wall_seconds")
        r.pop("agent")
    return sorted(rows, key=lambda r: (r["path_type"], r["difficulty"], r["episode_id"]))


def test_a_python_agent_gives_the_same_records_for_any_threads_and_batch(cli, data, tmp_path):
    run_eval(cli, data, tmp_path / "one", "py:random_agent:RandomAgent", "--threads", "1", "--batch", "1")
    run_eval(cli, data, tmp_path / "two", "py:random_agent:RandomAgent", "--threads", "2", "--batch", "3")
    run_eval(cli, data, tmp_path / "batched", "py:random_agent:BatchedRandomAgent", "--threads", "2", "--batch", "3")
    one = records(tmp_path / "one")
    assert len(one) == 12
    assert one == records(tmp_path / "two") == records(tmp_path / "batched")
    assert sum(r["steps"] for r in one) > 12  # it walked
    config = (tmp_path / "one" / "config.yaml").read_text()
    assert "agent: py:random_agent:RandomAgent" in config


def test_options_are_keyword_arguments_and_runs_resume(cli, data, tmp_path):
    options = tmp_path / "options.yaml"
    options.write_text("stop_probability: 1.0\n")
    out = tmp_path / "run"
    run_eval(cli, data, out, "py:random_agent:RandomAgent", "--agent-config", str(options))
    rows = records(out)
    assert all(r["steps"] == 1 and r["stop_called"] for r in rows)  # STOP at the first step, every time
    assert "stop_probability: 1" in (out / "config.yaml").read_text()
    # An interrupted run (its last records lost) resumes to the same records.
    lines = (out / "episodes.jsonl").read_text().splitlines(keepends=True)
    (out / "episodes.jsonl").write_text("".join(lines[:5]))
    run_eval(cli, data, out, "py:random_agent:RandomAgent", "--agent-config", str(options), "--resume")
    assert records(out) == rows


def test_agent_failures_become_records_naming_the_python_error(cli, data, tmp_path):
    out = tmp_path / "raises"
    run_eval(cli, data, out, "py:failing_agents:RaisesInAct")
    rows = records(out)
    assert all(r["termination"] == "agent_error" for r in rows)
    assert all("step three is broken" in r["message"] and "RuntimeError" in r["message"] for r in rows)
    rows = records(run_eval(cli, data, tmp_path / "nonsense", "py:failing_agents:ReturnsNonsense") and tmp_path / "nonsense")
    assert all("'fly'" in r["message"] for r in rows)
    options = tmp_path / "shape.yaml"
    options.write_text("width: 32\nheight: 24\n")
    rows = records(run_eval(cli, data, tmp_path / "shapes", "py:failing_agents:GoalShapes", "--agent-config",
                            str(options)) and tmp_path / "shapes")
    assert all(r["termination"] != "agent_error" and r["steps"] == 1 for r in rows), rows[0]["message"]


def test_bad_agents_are_clear_errors(cli, data, tmp_path):
    p = run_eval(cli, data, tmp_path / "a", "py:no_such_module_here:Agent", check=False)
    assert p.returncode != 0 and "no_such_module_here" in p.stderr
    p = run_eval(cli, data, tmp_path / "b", "py:random_agent:NoSuchClass", check=False)
    assert p.returncode != 0 and "NoSuchClass" in p.stderr
    p = run_eval(cli, data, tmp_path / "c", "py:not a name", check=False)
    assert p.returncode != 0 and "py:<module>:<Class>" in p.stderr
    p = run_eval(cli, data, tmp_path / "d", "py:failing_agents:PlainActBatch", check=False)
    assert p.returncode != 0 and "act_batch must be a classmethod or staticmethod" in p.stderr, p.stderr


def seen_by(cli, data, tmp_path, cls):
    """What py:sensor_agents:<cls> saw: its records and its calls, reset's and act's."""
    out, record = tmp_path / cls, tmp_path / f"{cls}.jsonl"
    options = tmp_path / f"{cls}.yaml"
    options.write_text(f"record: '{record}'\n")
    run_eval(cli, data, out, f"py:sensor_agents:{cls}", "--agent-config", str(options), "--threads", "2",
             "--batch", "2")
    rows = records(out)
    assert len(rows) == 12 and all(r["termination"] != "agent_error" and r["steps"] == 1 for r in rows), rows
    calls = [json.loads(line) for line in record.read_text().splitlines()]
    resets = [{k: v for k, v in c.items() if k not in ("call", "protocol")} for c in calls if c["call"] == "reset"]
    # Every reset names the run's protocol: this run renders 32 x 24.
    protocol = {"width": 32, "height": 24, "hfov_deg": 120.0, "camera_height_m": 1.25, "forward_step_m": 0.25,
                "turn_deg": 15.0, "success_radius_m": 1.0}
    assert all(c["protocol"] == protocol for c in calls if c["call"] == "reset"), calls[0]
    acts = [{k: v for k, v in c.items() if k != "call"} for c in calls if c["call"] == "act"]
    assert len(resets) == len(acts) == 12
    return out, resets, acts


def test_python_agents_see_only_the_sensors_they_declare(cli, data, tmp_path):
    rgb, depth = [[24, 32, 3], "uint8"], [[24, 32], "float32"]
    _, resets, acts = seen_by(cli, data, tmp_path, "Recorder")  # nothing declared: both, no pose
    assert all(g == {"rgb": rgb, "depth": depth} for g in resets), resets[0]
    assert all(o["rgb"] == rgb and o["depth"] == depth and "pose" not in o for o in acts), acts[0]
    # sensors = (): nothing rendered; the goal and every observation hold None.
    out, resets, acts = seen_by(cli, data, tmp_path, "Blind")
    assert all(g == {"rgb": None, "depth": None} for g in resets), resets[0]
    assert all(o["rgb"] is None and o["depth"] is None and "pose" not in o for o in acts), acts[0]
    assert "uses_pose: true" not in (out / "config.yaml").read_text()
    _, resets, acts = seen_by(cli, data, tmp_path, "DepthOnly")
    assert all(g == {"rgb": None, "depth": depth} for g in resets), resets[0]
    assert all(o["rgb"] is None and o["depth"] == depth for o in acts), acts[0]


def test_a_python_agent_that_declares_uses_pose_gets_the_pose(cli, data, tmp_path):
    out, resets, acts = seen_by(cli, data, tmp_path, "BlindWithPose")
    assert all(g == {"rgb": None, "depth": None} for g in resets), resets[0]
    for o in acts:
        assert o["rgb"] is None and o["depth"] is None
        pose = o["pose"]
        assert len(pose["position"]) == 3 and len(pose["rotation"]) == 4, pose
        assert all(math.isfinite(v) for v in pose["position"] + pose["rotation"] + [pose["yaw_deg"]]), pose
    assert len({json.dumps(o["pose"]) for o in acts}) > 1  # each episode's own start
    assert "uses_pose: true" in (out / "config.yaml").read_text()  # tables mark its rows


def test_bad_declarations_are_clear_errors(cli, data, tmp_path):
    p = run_eval(cli, data, tmp_path / "sonar", "py:failing_agents:UnknownSensor", check=False)
    assert p.returncode != 0, p.stderr
    assert "failing_agents:UnknownSensor" in p.stderr and "sensors" in p.stderr and "'sonar'" in p.stderr, p.stderr
    p = run_eval(cli, data, tmp_path / "three", "py:failing_agents:SensorsNotIterable", check=False)
    assert p.returncode != 0 and "sensors = 3" in p.stderr and "not iterable" in p.stderr, p.stderr
    p = run_eval(cli, data, tmp_path / "yes", "py:failing_agents:PoseAsString", check=False)
    assert p.returncode != 0, p.stderr
    assert "failing_agents:PoseAsString" in p.stderr and "uses_pose = 'yes'" in p.stderr, p.stderr
