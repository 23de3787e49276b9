#!/usr/bin/env bash
# WayNet's two heads (results/feudalnav/README.md, "WayNet's head"): each
# trained on the demonstrations from the shipped model's HLM (its features
# encoded for DEMOS), beside the shipped Cl worker and goal thresholds, so the
# WayNet is the only difference; then each model, and the shipped one, run on
# validation episodes made in train homes (never test homes) with the goal
# checked every 2nd decision and every decision (the default); the tables and
# failure classes of all. A benchmark script (about 10 minutes a head, 3 an
# evaluation of 60 episodes, on 2 cores).
#
# Usage: scripts/waynet-heads.sh DEMOS TRAIN_SCENES OUT FRACTION VAL_EPISODES...
#   DEMOS: `navbench demos generate --scenes TRAIN_SCENES --preset paper`
#   FRACTION: WayNet's --frame-fraction (1 = the cpu preset's 12 epochs)
#   VAL_EPISODES: e.g. `navbench episodes generate --scenes TRAIN_SCENES --preset quick --seed 5`
#   HEADS (environment): the heads to train, default "regression heatmap".
#   Interrupted runs resume; finished ones are kept.
set -euo pipefail
[ $# -ge 5 ] || { sed -n '2,17p' "$0" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
demos=$1 scenes=$2 out=$3 fraction=$4
shift 4
shipped=$root/models/feudalnav-cpu
models=(shipped)
for head in ${HEADS:-regression heatmap}; do
  model=$out/$head
  mkdir -p "$model"
  [ -d "$model/worker-cl" ] || cp -r "$shipped/worker-cl" "$model/"
  [ -f "$model/goal_calibration.json" ] || cp "$shipped/goal_calibration.json" "$model/"
  # One torch thread: with two, a core shared with anything else slows training several-fold.
  "$navbench" train feudalnav --demos "$demos" --scenes "$scenes" --out "$model" --preset cpu --hlm "$shipped/hlm" \
    --waynet-head "$head" --frame-fraction "$fraction" --threads 1 --workers 1 --resume
  models+=("$head")
done
runs=()
for episodes in "$@"; do
  set_name=$(basename "$episodes")
  for name in "${models[@]}"; do
    model=$shipped
    [ "$name" = shipped ] || model=$out/$name
    for every in 2 1; do
      options=$out/options/${name}_every$every.yaml
      mkdir -p "$out/options"
      printf 'model: %s\ngoal_every: %s\n' "$(realpath --relative-to="$out/options" "$model")/model.json" "$every" > "$options"
      dir=$out/val/$set_name/${name}_every$every
      runs+=("$dir")
      [ -f "$dir/summary.json" ] && continue  # finished
      resume=()
      [ -f "$dir/episodes.jsonl" ] && resume=(--resume)
      echo "waynet heads: $name, goal every $every, $set_name -> $dir" >&2
      "$navbench" eval --agent feudalnav --agent-config "$options" --episodes "$episodes" --scenes "$scenes" \
        --threads 2 --batch 4 --out "$dir" --progress log "${resume[@]}" > /dev/null
    done
  done
done
"$navbench" table "${runs[@]}" | tee "$out/val_table.md"
"$navbench" failures "${runs[@]}" | tee "$out/val_failures.txt"
"$navbench" failures "${runs[@]}" --json > "$out/val_failures.json"
