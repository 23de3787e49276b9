"""Python agents through the C++ evaluator (`navbench eval --agent
py:module:Class`): the same records for any threads and batch, options as
keyword arguments, act_batch, resume, and errors that name their cause."""
import json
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
