"""Steps per second of Python-driven stepping, beside the C++ `bench sim`.

    python3 -m navbench.bench --data DIR [--steps N] [--sizes 128x128,640x480] [--json]
    python3 -m navbench.bench --data DIR --vector [--envs 4,8] [--threads 2] [--json]

DIR holds episodes/<set>/ and scenes/ (as `navbench bench eval --data`
writes them); the walk starts at the first episode's start in its home.
Each size runs a seeded walk (mostly forward, a few turns after a
collision) through navbench.Simulator, observations copied out as numpy
arrays, then `navbench bench sim` on the same home and size for the C++
figure. The CLI is --navbench, $NAVBENCH_CLI or `navbench` on PATH.

--vector measures navbench.VectorImageNavEnv instead: for each B, random
actions from a numpy generator through step() (batched numpy observations
and the reward), against the same envs stepped by a C++ loop
(native_steps_per_second), at the first size.
"""
import argparse
import json
import os
import pathlib
import random
import shutil
import subprocess
import sys
import time

import numpy as np

import navbench


def python_walk(scene, start, width, height, steps, seed=1):
    sim = navbench.Simulator(str(scene), width=width, height=height)
    obs = sim.reset(start, 0.0)
    rng = random.Random(seed)
    turning, turn = 0, "turn_left"
    for _ in range(20):  # warm-up, as bench sim does
        obs = sim.step("turn_left")
    t0 = time.perf_counter()
    for _ in range(steps):
        if obs["collided"] and turning == 0:
            turning, turn = rng.randint(2, 7), rng.choice(("turn_left", "turn_right"))
        if turning > 0:
            turning -= 1
            action = turn
        else:
            u = rng.random()
            action = "move_forward" if u < 0.8 else ("turn_left" if u < 0.9 else "turn_right")
        obs = sim.step(action)
    seconds = time.perf_counter() - t0
    return steps / seconds


def cpp_walk(cli, scene, width, height, steps):
    out = subprocess.run([str(cli), "bench", "sim", "--scene", str(scene), "--width", str(width), "--height",
                          str(height), "--steps", str(steps), "--threads", "1", "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["steps_per_second"]


def vector_walk(episodes, scenes, num_envs, threads, width, height, steps, seed=1):
    env = navbench.VectorImageNavEnv(episodes, scenes, num_envs=num_envs, threads=threads, width=width,
                                     height=height, seed=seed)
    env.reset()
    rng = np.random.default_rng(seed)
    for _ in range(10):  # warm-up: homes load, contexts start
        env.step(rng.integers(0, 3, num_envs))
    t0 = time.perf_counter()
    done = 0
    while done < steps:
        actions = np.where(rng.random(num_envs) < 0.9, rng.integers(0, 3, num_envs), 3)
        env.step(actions)
        done += num_envs
    python = done / (time.perf_counter() - t0)
    native = env.native_steps_per_second(steps, seed)
    return {"num_envs": num_envs, "threads": threads, "width": width, "height": height, "steps": done,
            "python_steps_per_second": python, "cpp_steps_per_second": native, "python_over_cpp": python / native}


def find_cli(given):
    for c in (given, os.environ.get("NAVBENCH_CLI"), shutil.which("navbench")):
        if c and pathlib.Path(c).exists():
            return pathlib.Path(c)
    return None


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m navbench.bench", description=__doc__.splitlines()[0])
    p.add_argument("--data", required=True, help="benchmark data: episodes/<set>/ and scenes/")
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--sizes", default="128x128,640x480", help="comma-separated WxH")
    p.add_argument("--navbench", help="the navbench CLI, for the C++ figure")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--vector", action="store_true", help="navbench.VectorImageNavEnv against its C++ loop")
    p.add_argument("--envs", default="4,8", help="--vector: comma-separated B")
    p.add_argument("--threads", type=int, default=2, help="--vector: C++ worker threads")
    a = p.parse_args(argv)
    data = pathlib.Path(a.data)
    sets = sorted((data / "episodes").iterdir()) if (data / "episodes").is_dir() else []
    if not sets:
        p.error(f"{data / 'episodes'} holds no episode set")
    if a.vector:
        width, height = (int(v) for v in a.sizes.split(",")[0].lower().split("x"))
        rows = [vector_walk(sets[0], data / "scenes", int(b), min(a.threads, int(b)), width, height, a.steps)
                for b in a.envs.split(",")]
        if a.json:
            print(json.dumps({"episodes": str(sets[0]), "vector": rows}))
        else:
            for r in rows:
                print(f"B={r['num_envs']} {r['width']}x{r['height']}: Python {r['python_steps_per_second']:.0f} steps/s, "
                      f"C++ {r['cpp_steps_per_second']:.0f} ({100 * r['python_over_cpp']:.0f}%)", flush=True)
        return 0
    episode = navbench.load_episodes(sets[0])[0]
    scene = data / "scenes" / episode.scene_id
    cli = find_cli(a.navbench)
    rows = []
    for size in a.sizes.split(","):
        try:
            width, height = (int(v) for v in size.lower().split("x"))
        except ValueError:
            p.error(f"--sizes: '{size}' is not WxH")
        row = {"width": width, "height": height, "steps": a.steps,
               "python_steps_per_second": python_walk(scene, episode.start["position"], width, height, a.steps)}
        if cli:
            row["cpp_steps_per_second"] = cpp_walk(cli, scene, width, height, a.steps)
            row["python_over_cpp"] = row["python_steps_per_second"] / row["cpp_steps_per_second"]
        rows.append(row)
        if not a.json:
            extra = (f", C++ {row['cpp_steps_per_second']:.0f} steps/s ({100 * row['python_over_cpp']:.0f}%)"
                     if cli else " (no navbench CLI found for the C++ figure)")
            print(f"{width}x{height}: Python {row['python_steps_per_second']:.0f} steps/s{extra}", flush=True)
    if a.json:
        print(json.dumps({"scene": str(scene), "sizes": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
