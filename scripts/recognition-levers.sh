#!/usr/bin/env bash
# The goal recogniser's matcher levers (results/feudalnav/README.md): `bench
# recognition` once per matcher, each with thresholds recalibrated for it on
# other train-home episodes (the rule `train feudalnav` uses), then one table
# of their figures. A benchmark script (minutes), not part of ctest.
#
# Usage: scripts/recognition-levers.sh TRAIN_SCENES OUT_DIR [EPISODES=60] [LEVER...]
#   TRAIN_SCENES: train homes (`navbench scenes generate --set train`)
#   LEVER: name=bench options; default: the list below. A lever whose
#   recognition.json exists is not rerun.
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,10p' "$0" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
scenes=$1 out=$2 episodes=${3:-60}
shift $(( $# >= 3 ? 3 : 2 ))
levers=("$@")
[ ${#levers[@]} -gt 0 ] || levers=(
  "orb1024=--detector orb --filter ratio --features 1024 --saturation 50"
  "orb1024_sat25=--detector orb --filter ratio --features 1024 --saturation 25"
  "orb2048=--detector orb --filter ratio --features 2048 --saturation 50"
  "orb2048_gms=--detector orb --filter gms --features 2048 --saturation 50"
  "orb4096_gms=--detector orb --filter gms --features 4096 --saturation 50"
  "akaze1024=--detector akaze --filter ratio --features 1024 --saturation 50"
  "sift1024=--detector sift --filter ratio --features 1024 --saturation 50"
)
for lever in "${levers[@]}"; do
  name=${lever%%=*} opts=${lever#*=}
  [ -f "$out/$name/recognition.json" ] && continue
  echo "recognition levers: $name ($opts)" >&2
  # shellcheck disable=SC2086
  "$navbench" bench recognition --scenes "$scenes" --out "$out/$name" --episodes "$episodes" --recalibrate $opts > /dev/null
done
/usr/bin/python3 - "$out" <<'PY'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
print("| lever | matcher | alpha_m | psi | precision | recall | 0-0.5 m | 0.5-1 m | 1-2 m | walks: stop within 1 m | stop beyond | never | other places: inliers p99 / max | ms a check |")
print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for f in sorted(out.glob("*/recognition.json")):
    j = json.loads(f.read_text())
    m, r, w = j["matcher"], j["stop_rule"], j["walks"]
    a = j["aliasing_inliers"]["other_place_same_home"]
    band = {b["band"]: b["stop_rate"] for b in j["by_distance"]}
    fmt = lambda v, k=3: "-" if v is None else f"{v:.{k}f}"
    print(f"| {f.parent.name} | {m['detector']}/{m['filter']} {m['max_features']}, sat {m['inlier_saturation']} | "
          f"{r['alpha_m']:.2f} | {r['psi']:.2f} | {fmt(j['precision'])} | {fmt(j['recall'])} | {fmt(band['0-0.5 m'])} | "
          f"{fmt(band['0.5-1 m'])} | {fmt(band['1-2 m'])} | {fmt(w['first_stop_within_radius'])} | "
          f"{fmt(w['first_stop_beyond_radius'])} | {fmt(w['never_stops'])} | {a['p99']} / {a['max']} | {j['check_ms']:.1f} |")
PY
