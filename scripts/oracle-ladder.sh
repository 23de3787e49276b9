#!/usr/bin/env bash
# FeudalNav's oracle ladder (results/feudalnav/README.md): the same episodes
# run by the full agent, with the oracle stop, with the oracle waypoints, with
# both, and with SLING's last mile; then the Table 1 rows and the failure
# classes of each. A benchmark script (minutes to hours), not part of ctest.
#
# Usage: scripts/oracle-ladder.sh EPISODES_DIR SCENES_DIR OUT_DIR [LIMIT=20] [THREADS=2]
#   EPISODES_DIR: an NRNS-layout dataset (e.g. reproduce's data/episodes/medium-s0-n14)
#   LIMIT: episodes per split (0 = all). Interrupted runs resume.
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,9p' "$0" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
episodes=$1 scenes=$2 out=$3 limit=${4:-20} threads=${5:-2}
agents=(feudalnav feudalnav+oracle_stop feudalnav+oracle_waypoint feudalnav+oracle_stop+oracle_waypoint feudalnav+sling)
runs=()
for a in "${agents[@]}"; do
  dir=$out/${a//+/_}
  resume=()
  [ -f "$dir/episodes.jsonl" ] && resume=(--resume)
  echo "oracle ladder: $a -> $dir" >&2
  "$navbench" eval --agent "$a" --episodes "$episodes" --scenes "$scenes" --limit "$limit" --threads "$threads" \
    --batch 4 --out "$dir" --progress log "${resume[@]}" > /dev/null
  runs+=("$dir")
done
"$navbench" table "${runs[@]}" | tee "$out/ladder_table.md"
"$navbench" failures "${runs[@]}" | tee "$out/ladder_failures.txt"
"$navbench" failures "${runs[@]}" --json > "$out/ladder_failures.json"
