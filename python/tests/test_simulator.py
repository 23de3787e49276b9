"""The Python simulator against the C++ renderer: the same poses give the
same images, bit for bit (the CLI's `render` writes exact .npy files)."""
import subprocess

import numpy as np
import pytest

import navbench

W, H = 160, 120


def cli_render(cli, scene, position, yaw_deg, tmp_path, tag):
    rgb, depth = tmp_path / f"{tag}_rgb.npy", tmp_path / f"{tag}_depth.npy"
    subprocess.run([str(cli), "render", "--scene", str(scene), "--position", ",".join(repr(float(v)) for v in position),
                    "--yaw", repr(float(yaw_deg)), "--width", str(W), "--height", str(H), "--out",
                    str(tmp_path / f"{tag}.png"), "--rgb-npy", str(rgb), "--depth-npy", str(depth)],
                   check=True, capture_output=True)
    return np.load(rgb), np.load(depth)


def test_steps_and_renders_match_the_cpp_renderer(cli, data, tmp_path):
    episode = navbench.load_episodes(data["episodes"])[0]
    scene = data["scenes"] / episode.scene_id
    sim = navbench.Simulator(str(scene), width=W, height=H)
    start, yaw = episode.start["position"], episode.start_yaw_deg
    obs = sim.reset(start, yaw_deg=yaw)
    assert obs["rgb"].shape == (H, W, 3) and obs["rgb"].dtype == np.uint8
    assert obs["depth"].shape == (H, W) and obs["depth"].dtype == np.float32
    rgb, depth = cli_render(cli, scene, start, yaw, tmp_path, "start")
    assert np.array_equal(obs["rgb"], rgb)
    assert np.array_equal(obs["depth"], depth)
    # Forward steps keep the yaw: the pose after them names the same camera exactly.
    for _ in range(6):
        obs = sim.step(navbench.Action.MOVE_FORWARD)
    pose = sim.pose
    assert pose["yaw_deg"] == pytest.approx(yaw, abs=1e-4)
    assert np.hypot(pose["position"][0] - start[0], pose["position"][2] - start[2]) > 0.2  # it moved
    rgb, depth = cli_render(cli, scene, pose["position"], yaw, tmp_path, "moved")
    assert np.array_equal(obs["rgb"], rgb)
    assert np.array_equal(obs["depth"], depth)
    # render() from any pose, without moving the agent.
    view = sim.render(start, yaw_deg=yaw + 90.0)
    rgb, depth = cli_render(cli, scene, start, yaw + 90.0, tmp_path, "turned")
    assert np.array_equal(view["rgb"], rgb) and np.array_equal(view["depth"], depth)
    assert sim.pose["position"] == pose["position"]


def test_observations_are_copies_unless_asked_for_views(data):
    episode = navbench.load_episodes(data["episodes"])[0]
    scene = str(data["scenes"] / episode.scene_id)
    copying = navbench.Simulator(scene, width=W, height=H)
    first = copying.reset(episode.start["position"], episode.start_yaw_deg)["rgb"]
    kept = first.copy()
    for _ in range(3):
        copying.step("turn_left")
    assert np.array_equal(first, kept)  # a copy: later steps do not touch it
    viewing = navbench.Simulator(scene, width=W, height=H, copy=False)
    view = viewing.reset(episode.start["position"], episode.start_yaw_deg)["rgb"]
    assert not view.flags.writeable
    assert np.array_equal(view, kept)
    viewing.step("turn_left")
    assert not np.array_equal(view, kept)  # a view of the simulator's buffer: the turn shows in it


def test_bad_input_is_a_clear_error(data, tmp_path):
    with pytest.raises(navbench.Error, match="nothing_here.glb"):
        navbench.Simulator(str(tmp_path / "nothing_here.glb"))
    episode = navbench.load_episodes(data["episodes"])[0]
    sim = navbench.Simulator(str(data["scenes"] / episode.scene_id), width=32, height=24)
    with pytest.raises(navbench.Error, match="reset"):
        sim.step("move_forward")
    sim.reset(episode.start["position"], 0.0)
    with pytest.raises(navbench.Error, match="jump"):
        sim.step("jump")
    with pytest.raises(navbench.Error, match="finite"):
        sim.reset([float("nan"), 0.0, 0.0], 0.0)
    with pytest.raises(navbench.Error, match="episodes"):
        navbench.load_episodes(str(tmp_path / "episodes"))


def test_geodesic_is_the_episode_length(data):
    for episode in navbench.load_episodes(data["episodes"])[:6]:
        scene = str(data["scenes"] / episode.scene_id)
        d = navbench.geodesic(scene, episode.start["position"], episode.goal["position"])
        assert d == pytest.approx(episode.length_shortest, rel=1e-6)


def test_the_binding_benchmark_reports_both_figures(cli, data, capsys):
    from navbench import bench
    assert bench.main(["--data", str(data["episodes"].parent.parent), "--steps", "20", "--sizes", "32x24",
                       "--navbench", str(cli), "--json"]) == 0
    row = __import__("json").loads(capsys.readouterr().out)["sizes"][0]
    assert (row["width"], row["height"], row["steps"]) == (32, 24, 20)
    assert row["python_steps_per_second"] > 0 and row["cpp_steps_per_second"] > 0
