#!/usr/bin/env bash
# DD-PPO's run (results/ddppo/README.md), from a fresh clone, resumable:
#  1. data: the 50 train homes; RL episodes (the paper preset's 5,806) in the
#     45 that are not every tenth (train_009, train_019, ...), and validation
#     episodes (the medium preset's) in those five held-out homes;
#  2. train ddppo on the cpu preset to STEPS (default 10M) into OUT, resuming
#     from OUT's newest checkpoint or, when OUT is new, from the committed
#     models/ddppo-cpu (the checkpoint of an earlier sitting);
#  3. `ship`: copy OUT's newest checkpoint, policy, manifest and curve into
#     models/ddppo-cpu, draw curve.png and record the quick records the
#     records test compares with.
#
# Usage: scripts/ddppo.sh train [OUT] [STEPS] | scripts/ddppo.sh ship [OUT]
# OUT defaults to runs/ddppo-cpu. Every step skips what is already there.
set -euo pipefail
[ $# -ge 1 ] || { sed -n '2,15p' "$0" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
cd "$root"
out=${2:-runs/ddppo-cpu}
shipped=models/ddppo-cpu

data() {
  "$navbench" scenes generate --set train --count 50 --out runs/train50 > /dev/null
  mkdir -p runs/rlhomes runs/valhomes
  for f in runs/train50/train_*.glb; do
    b=$(basename "$f" .glb)
    case $b in *9) dir=runs/valhomes ;; *) dir=runs/rlhomes ;; esac
    ln -sf "../train50/$b.glb" "$dir/"
    ln -sf "../train50/$b.json" "$dir/"
  done
  [ -f runs/rltrain/generation.json ] ||
    "$navbench" episodes generate --scenes runs/rlhomes --preset paper --seed 11 --threads 2 --out runs/rltrain
  [ -f runs/valeps/generation.json ] ||
    "$navbench" episodes generate --scenes runs/valhomes --preset medium --seed 0 --threads 2 --out runs/valeps
}

case $1 in
  train)
    data
    if [ ! -d "$out/checkpoints" ] && [ -d "$shipped/checkpoints" ]; then
      mkdir -p "$(dirname "$out")"
      cp -r "$shipped" "$out"
    fi
    OMP_WAIT_POLICY=passive "$navbench" train ddppo --episodes runs/rltrain --scenes runs/train50 \
      --val-episodes runs/valeps --val-limit 10 --preset cpu --threads 2 --torch-threads 1 \
      --steps "${3:-10000000}" --out "$out" --resume
    ;;
  ship)
    last=$(ls -d "$out"/checkpoints/step_* | grep -v '\.tmp$' | sort | tail -1)
    rm -rf "$shipped.tmp"
    mkdir -p "$shipped.tmp/checkpoints"
    cp "$out/model.json" "$out/policy.pt" "$out/curve.csv" "$shipped.tmp/"
    cp -r "$last" "$shipped.tmp/checkpoints/"
    rm -rf "$shipped"
    mv "$shipped.tmp" "$shipped"
    "$navbench" viz curve "$shipped" --out "$shipped/curve.png"
    bash scripts/quick-records.sh ddppo "$shipped/quick_records.jsonl"
    echo "shipped $(basename "$last") to $shipped"
    ;;
  *) sed -n '2,15p' "$0" >&2; exit 2 ;;
esac
