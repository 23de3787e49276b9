#!/usr/bin/env bash
# Table 2's model, models/feudalnav_table2-cpu: the eight WayNets of Table
# 2's rows that the shipped FeudalNav lacks, beside its HLM, Cl worker, goal
# thresholds and H/RGBD-M WayNet (results/feudalnav/README.md, "WayNets for
# Table 2"). Table 2 on `medium` outlasts a sitting, and a resume refuses a
# model whose bytes changed, so its model is committed, not retrained.
#  1. data: the 50 train homes, the `paper` demonstrations (runs/demosP) and
#     their keypoint clusters, which the C map's WayNets learn on (runs/hlmP:
#     the shipped HLM plus clusters.json; 431 s on one core here);
#  2. train the eight WayNets into runs/t2model (resumes; 1,208 s on two
#     cores, 3,004 s on the one DD-PPO's training left free);
#  3. `ship`: models/feudalnav_table2-cpu: the eight WayNets, a copy of the
#     shipped H/RGBD-M one (git stores its bytes once), a manifest whose HLM
#     and worker are the shipped model's (../feudalnav-cpu/...), and the
#     quick records of its row C, 3 RGBD-M, Det, which its test compares with.
#
# Usage: scripts/table2-model.sh train | scripts/table2-model.sh ship
set -euo pipefail
[ $# -eq 1 ] || { sed -n '2,17p' "$0" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
cd "$root"
shipped=models/feudalnav-cpu out=models/feudalnav_table2-cpu model=runs/t2model
waynets=none-rgb,none-rgbd,none-3rgbd,C-rgbd-m,C-3rgbd-m,A-rgbd-m,A-3rgbd-m,H-3rgbd-m
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

case $1 in
  train)
    "$navbench" scenes generate --set train --count 50 --out runs/train50 > /dev/null
    [ -f runs/demosP/manifest.json ] ||
      "$navbench" demos generate --scenes runs/train50 --preset paper --threads 2 --out runs/demosP
    if [ ! -f runs/hlmP/clusters.json ]; then
      rm -rf runs/hlmP
      cp -r "$shipped/hlm" runs/hlmP
      "$navbench" hlm clusters --demos runs/demosP --scenes runs/train50 --out runs/hlmP --threads 2
    fi
    if [ ! -d "$model" ]; then
      cp -r "$shipped" "$model.tmp"
      cp runs/hlmP/clusters.json "$model.tmp/hlm/"
      mv "$model.tmp" "$model"
    fi
    "$navbench" train feudalnav --demos runs/demosP --scenes runs/train50 --out "$model" --preset cpu \
      --hlm "$shipped/hlm" --waynets "$waynets" --waynet-head heatmap --frame-fraction 0.25 --threads 2 --resume
    ;;
  ship)
    rm -rf "$out.tmp"
    mkdir -p "$out.tmp"
    for d in "$model"/waynet-*/; do
      name=$(basename "$d")
      mkdir -p "$out.tmp/$name"
      cp "$d/model.json" "$d/waynet.pt" "$out.tmp/$name/"
    done
    /usr/bin/python3 - "$model/model.json" "$out.tmp/model.json" <<'EOF'
import json, sys
m = json.load(open(sys.argv[1]))
# The shipped model's parts, where they lie beside this directory.
m["hlm"] = "../feudalnav-cpu/hlm"
m["worker"] = "../feudalnav-cpu/worker-cl"
m["goal_calibration"] = "../feudalnav-cpu/goal_calibration.json"
with open(sys.argv[2], "w") as f:
    f.write(json.dumps(m, indent=2, ensure_ascii=False) + "\n")
EOF
    rm -rf "$out"
    mv "$out.tmp" "$out"
    printf 'model: %s/%s/model.json\nmpm: C\nwaynet: 3rgbd-m\nworker: det\n' "$(pwd -P)" "$out" > runs/table2-records.yaml
    bash scripts/quick-records.sh feudalnav "$out/quick_records.jsonl" --agent-config runs/table2-records.yaml
    echo "shipped $out ($(du -sh "$out" | cut -f1))"
    ;;
  *) sed -n '2,17p' "$0" >&2; exit 2 ;;
esac
