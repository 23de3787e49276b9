#!/usr/bin/env bash
# FeudalNav's stop thresholds chosen per episode on its own rollouts, in
# train homes only (results/feudalnav/README.md, "False stops: the stop
# rule replayed"): episodes generated in TRAIN_SCENES (medium preset, every 5th of
# each split: 20 per split spread over the homes), run by feudalnav+nostop
# (the agent that never stops: until its first stop FeudalNav walks exactly
# so) with trajectories, then `bench recognition --episode-budget` replays the
# stop rule on every pose (OUT_DIR/bench/recognition.json: where each episode
# first stops, the alpha_m/psi frontier) and writes into MODEL_DIR/model.json
# the goal.pose_stop_m of feudalnav+posecheck that stops first within 1 m in
# the most episodes while stopping first beyond 1 m in at most BUDGET of them
# (1: no cap, the most successes). A benchmark script (about 25 minutes for
# 120 episodes on 2 cores), not part of ctest. Interrupted runs resume.
#
# Usage: scripts/recalibrate-goal.sh MODEL_DIR TRAIN_SCENES OUT_DIR [BUDGET=1] [SEED=21] [THREADS=2]
#   MODEL_DIR: a FeudalNav model directory, changed in place (copy it first to compare)
#   TRAIN_SCENES: train homes (test homes are refused), e.g. the 11th-50th train homes
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,17p' "$0" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
model=$1 scenes=$2 out=$3 budget=${4:-1} seed=${5:-21} threads=${6:-2}
homes=$(ls "$scenes"/*.glb | wc -l)
mkdir -p "$out"
if [ ! -f "$out/episodes/generation.json" ]; then
  "$navbench" episodes generate --scenes "$scenes" --preset medium --seed "$seed" --out "$out/all_episodes" > /dev/null
  python3 - "$out/all_episodes" "$out/episodes" <<'PY'
import gzip, json, os, sys
src, dst = sys.argv[1], sys.argv[2]
for path_type in ("straight", "curved"):
    os.makedirs(f"{dst}/{path_type}", exist_ok=True)
    for difficulty in ("easy", "medium", "hard"):
        name = f"{path_type}/test_{difficulty}.json.gz"
        with gzip.open(f"{src}/{name}", "rt") as f:
            split = json.load(f)
        split["episodes"] = split["episodes"][::5]
        with gzip.open(f"{dst}/{name}", "wt") as f:
            json.dump(split, f)
with open(f"{src}/generation.json") as f:
    generation = json.load(f)
generation["subset"] = "every 5th episode of each split (goal calibration rollouts)"
with open(f"{dst}/generation.json", "w") as f:
    json.dump(generation, f, indent=2)
PY
fi
printf 'model: %s\n' "$(cd "$model" && pwd)/model.json" > "$out/nostop.yaml"
resume=()
[ -f "$out/nostop/episodes.jsonl" ] && resume=(--resume)
OMP_WAIT_POLICY=passive "$navbench" eval --agent feudalnav+nostop --agent-config "$out/nostop.yaml" \
  --episodes "$out/episodes" --scenes "$scenes" --threads "$threads" --batch 4 --trajectories \
  --out "$out/nostop" --progress log "${resume[@]}" > /dev/null
# One torch thread: the replay is sequential, and a second spins (OpenMP) when a core is busy.
OMP_WAIT_POLICY=passive "$navbench" bench recognition --scenes "$scenes" --homes "$homes" --model "$model/model.json" \
  --out "$out/bench" --trajectories "$out/nostop/trajectories" --every 1 --episode-budget "$budget" \
  --write-model "$model/model.json" --threads 1
