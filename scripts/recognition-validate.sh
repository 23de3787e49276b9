#!/usr/bin/env bash
# The recogniser levers by FeudalNav's success on validation episodes made in
# train homes (never test homes): for each lever that
# scripts/recognition-levers.sh measured, a model directory that is the
# shipped one but for its goal matcher and recalibrated thresholds (the
# other parts linked, not copied), one evaluation, then the table and the
# failure classes of all. A benchmark script (minutes per lever).
#
# Usage: scripts/recognition-validate.sh LEVERS_DIR VAL_EPISODES TRAIN_SCENES [LIMIT=10] [THREADS=2] [LEVER...]
#   VAL_EPISODES: e.g. `navbench episodes generate --scenes TRAIN_SCENES --preset medium --seed 5 --out V`
#   Interrupted runs resume.
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,11p' "$0" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
levers=$1 episodes=$2 scenes=$3 limit=${4:-10} threads=${5:-2}
shift $(( $# >= 5 ? 5 : $# ))
names=("$@")
[ ${#names[@]} -gt 0 ] || for f in "$levers"/*/recognition.json; do names+=("$(basename "$(dirname "$f")")"); done
shipped=$root/models/feudalnav-cpu
runs=()
for name in "${names[@]}"; do
  model=$levers/models/$name
  mkdir -p "$model"
  for part in hlm waynet-H-rgbd-m worker-cl goal_calibration.json; do ln -sfn "$shipped/$part" "$model/$part"; done
  /usr/bin/python3 - "$shipped/model.json" "$levers/$name/recognition.json" "$model/model.json" <<'PY'
import json, sys
model = json.load(open(sys.argv[1]))
bench = json.load(open(sys.argv[2]))
goal = dict(model["goal"])
goal.update({k: bench["matcher"][k] for k in ("detector", "filter", "max_features", "inlier_saturation")})
if "calibration" in bench:
    goal.update({k: bench["calibration"]["thresholds"][k] for k in ("alpha_k", "alpha_m", "psi", "gate")})
model["goal"] = goal
json.dump(model, open(sys.argv[3], "w"), indent=2)
PY
  printf 'model: model.json\n' > "$model/options.yaml"  # relative to the options file
  dir=$levers/val/$name
  resume=()
  [ -f "$dir/episodes.jsonl" ] && resume=(--resume)
  echo "recognition validate: $name -> $dir" >&2
  "$navbench" eval --agent feudalnav --agent-config "$model/options.yaml" --episodes "$episodes" --scenes "$scenes" \
    --limit "$limit" --threads "$threads" --batch 4 --out "$dir" --progress log "${resume[@]}" > /dev/null
  runs+=("$dir")
done
"$navbench" table "${runs[@]}" | tee "$levers/val_table.md"
"$navbench" failures "${runs[@]}" | tee "$levers/val_failures.txt"
