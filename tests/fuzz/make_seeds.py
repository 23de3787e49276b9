#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora, tests/data/fuzz/<target>/seed-*,
from the project's own fixtures. Each seed is the target's selector byte (see
the target's header comment) followed by a fixture file.

Usage: make_seeds.py BUILD_DIR   (after ctest made BUILD_DIR/tests/*_quick_data)
The weight files are not copied here (they are large and already in
models/): scripts/fuzz.sh adds them to its working corpus.
"""
import pathlib
import shutil
import sys

root = pathlib.Path(__file__).resolve().parents[2]
build = pathlib.Path(sys.argv[1]).resolve()
out = root / "tests" / "data" / "fuzz"


def seed(target, name, selector, payload):
    d = out / target
    d.mkdir(parents=True, exist_ok=True)
    (d / f"seed-{name}").write_bytes(bytes([selector]) + payload)


# Meshes: selector bits 0-1 pick .glb/.obj/.ply/.gltf, bit 2 Z up.
ext = root / "tests" / "data" / "external"
seed("mesh", "simple_room.glb", 0, (ext / "simple_room.glb").read_bytes())
seed("mesh", "simple_room-zup.glb", 4, (ext / "simple_room.glb").read_bytes())
box_obj = b"""v 0 0 0\nv 4 0 0\nv 4 0 3\nv 0 0 3\nv 0 2.5 0\nv 4 2.5 0\nv 4 2.5 3\nv 0 2.5 3
f 1 2 3\nf 1 3 4\nf 5 7 6\nf 5 8 7\nf 1 5 6\nf 1 6 2\nf 4 3 7\nf 4 7 8\n"""
seed("mesh", "box.obj", 1, box_obj)
box_ply = b"""ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z
element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n4 0 0\n4 0 3\n0 0 3\n3 0 1 2\n3 0 2 3\n"""
seed("mesh", "floor.ply", 2, box_ply)

# Episode files: bit 0 .json.gz (else .json), bits 1-3 the split.
eps = build / "tests" / "eval_quick_data" / "episodes" / "quick-s0-n3"
splits = [("straight", "easy"), ("straight", "medium"), ("straight", "hard"),
          ("curved", "easy"), ("curved", "medium"), ("curved", "hard")]
for k, (path, diff) in enumerate(splits):
    seed("episodes", f"{path}_{diff}.json.gz", 1 | (k << 1), (eps / path / f"test_{diff}.json.gz").read_bytes())
import gzip
seed("episodes", "straight_easy.json", 0, gzip.decompress((eps / "straight" / "test_easy.json.gz").read_bytes()))

# Demonstrations: bit 0 the manifest, else a trajectory.
demos = build / "tests" / "demos_quick_data"
for kind in ("quick", "shortest"):
    seed("demos", f"{kind}-manifest.json", 1, (demos / kind / "manifest.json").read_bytes())
    first = sorted((demos / kind).glob("trajectory_*.json"))[0]
    seed("demos", f"{kind}-{first.name}", 0, first.read_bytes())

# Agent configs: the byte picks the agent in registry order (random, oracle,
# feudalnav, bc_gru, bc_metric_map, feudalnav+sling, bc_gru+sling, nrns,
# nrns+navmesh, ddppo).
seed("agent_config", "random.yaml", 0, b"seed: 7\n")
seed("agent_config", "oracle.yaml", 1, b"{}\n")
for f in sorted((root / "configs" / "feudalnav").glob("*.yaml")):
    seed("agent_config", f"feudalnav-{f.name}", 2, f.read_bytes())
seed("agent_config", "bc_gru.yaml", 3, b"torch_threads: 1\n")
seed("agent_config", "bc_metric_map.yaml", 4, b"torch_threads: 2\n")
seed("agent_config", "feudalnav+sling.yaml", 5, b"agent_options:\n  goal_every: 2\n")
seed("agent_config", "nrns.yaml", 7, b"switch_threshold: 0.7\nghost_validity: depth\n")
seed("agent_config", "nrns+navmesh.yaml", 8, b"torch_threads: 1\n")
seed("agent_config", "ddppo.yaml", 9, b"sample: false\ntorch_threads: 1\n")

# Sim configs: the shipped ones (no selector byte: the whole input is the file).
for f in sorted((root / "configs" / "sim").glob("*.yaml")):
    d = out / "sim_config"
    d.mkdir(parents=True, exist_ok=True)
    (d / f"seed-{f.name}").write_bytes(f.read_bytes())
(out / "sim_config" / "seed-bad-negative.yaml").write_bytes(b"actuation_noise:\n  turn_std_deg: -1\n")
(out / "sim_config" / "seed-bad-key.yaml").write_bytes(b"pose_noise: {drift: 1}\nsliding: [1]\n")

# Models: the manifests (selectors as fuzz_model.cpp's kFiles).
models = root / "models"
for k, rel in enumerate(["feudalnav-cpu/model.json", "feudalnav-cpu/hlm/model.json",
                         "feudalnav-cpu/waynet-H-rgbd-m/model.json", "feudalnav-cpu/worker-cl/model.json"]):
    seed("model", rel.replace("/", "_"), k, (models / rel).read_bytes())
seed("model", "bc_gru-cpu_model.json", 6, (models / "bc_gru-cpu" / "model.json").read_bytes())
seed("model", "nrns-cpu_model.json", 7, (models / "nrns-cpu" / "model.json").read_bytes())
seed("model", "ddppo-cpu_model.json", 8, (models / "ddppo-cpu" / "model.json").read_bytes())

# Run directories: selectors as fuzz_run_dir_resume.cpp's kFiles.
run = out / "run_dir"
for k, name in enumerate(["episodes.jsonl", "ranks/rank-1.jsonl", "config.yaml", "provenance.json"]):
    src = run / ("episodes.jsonl" if name.startswith("ranks/") else name)
    seed("run_dir_resume", name.replace("/", "_"), k, src.read_bytes())
records = (run / "episodes.jsonl").read_bytes()
seed("run_dir_resume", "episodes-torn-tail.jsonl", 0, records[: len(records) - 40])
print(f"seeds written under {out}")
