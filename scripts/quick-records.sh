#!/usr/bin/env bash
# The quick records a shipped model's records test compares with
# (tests/support/CommittedRecords.h): `eval` of AGENT on the first episode of
# every split of the test suite's quick data (ctest makes it; EVAL_DATA
# overrides), on one thread, written to OUT (a model's quick_records.jsonl).
# Further arguments go to `eval` (an --agent-config, a --sim-config).
#
# Usage: scripts/quick-records.sh AGENT OUT [EVAL_OPTION...]
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,8p' "$0" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
agent=$1 out=$2
shift 2
data=${EVAL_DATA:-$root/build/tests/eval_quick_data}
run=$root/runs/quick-records-$agent
rm -rf "$run"
"$navbench" eval --agent "$agent" --episodes "$data/episodes/quick-s0-n3" --scenes "$data/scenes" \
  --limit 1 --threads 1 --progress quiet --out "$run" "$@" > /dev/null
cp "$run/episodes.jsonl" "$out"
