#!/usr/bin/env bash
# Geodesic accuracy and speed over a set of homes: runs `navbench bench
# geodesic --json` on every scene of SCENES_DIR (optionally with the pairs of
# an episode dataset) and prints the per-scene lines plus pooled figures.
# Usage: scripts/bench-geodesic.sh SCENES_DIR [EPISODES_DIR] [-- extra bench flags]
# Example: scripts/bench-geodesic.sh runs/quick/data/scenes runs/quick/data/episodes/quick-s0-n14
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
scenes=${1:?usage: $0 SCENES_DIR [EPISODES_DIR] [-- bench flags]}
shift
episodes=""
if [ $# -gt 0 ] && [ "$1" != "--" ]; then episodes=$1; shift; fi
[ "${1:-}" = "--" ] && shift
py=/usr/bin/python3; [ -x "$py" ] || py=python3
out=$(mktemp)
trap 'rm -f "$out"' EXIT
n=$(ls "$scenes"/*.glb | wc -l)
i=0
for scene in "$scenes"/*.glb; do
  i=$((i + 1))
  echo "bench-geodesic: $i/$n $(basename "$scene")" >&2
  args=(bench geodesic --scene "$scene" --json "$@")
  [ -n "$episodes" ] && args+=(--episodes "$episodes")
  "$navbench" "${args[@]}" 2>/dev/null >> "$out"
done
"$py" - "$out" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
def pooled(key):
    return [r[key] for r in rows if key in r]
print(json.dumps({
    "scenes": len(rows),
    "queries": sum(r["queries"] for r in rows),
    "independent_queries": sum(r["independent_queries"] for r in rows),
    "error_vs_independent_median_max_over_scenes": max(pooled("error_vs_independent_median")),
    "error_vs_independent_p99_max_over_scenes": max(pooled("error_vs_independent_p99")),
    "shorter_than_independent_by_0.5pct": sum(pooled("shorter_than_independent_by_0.5pct")),
    "reachability_disagrees_with_independent": sum(pooled("reachability_disagrees_with_independent")),
    "error_vs_exact_max": max(pooled("error_vs_exact_max")),
    "ms_per_query_mean": sum(pooled("ms_per_query")) / len(rows),
    "prepare_seconds_mean": sum(pooled("prepare_seconds")) / len(rows),
    **({"stored_vs_geodesic_median_max_over_scenes": max(pooled("stored_vs_geodesic_median")),
        "stored_vs_independent_median_per_scene": pooled("stored_vs_independent_median"),
        "stored_vs_independent_p95_per_scene": pooled("stored_vs_independent_p95"),
        "stored_vs_independent_max_over_scenes": max(pooled("stored_vs_independent_max"))}
       if pooled("stored_vs_geodesic_median") else {}),
}, indent=2))
PY
