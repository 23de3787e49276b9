#!/usr/bin/env bash
# scripts/committed-run.sh: a run saved with five of its twelve records,
# removed, restored and resumed, ends with all twelve, the five unchanged;
# the saved files carry no path of this checkout. Args: NAVBENCH EVAL_DATA.
set -euo pipefail
navbench=$1 data=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run=$work/run committed=$work/committed
eval_run() {
  "$navbench" eval --agent random --episodes "$data/episodes/quick-s0-n3" --scenes "$data/scenes" --limit 2 \
    --threads 1 --progress quiet --out "$run/random" "$@" > /dev/null
}
eval_run
[ "$(wc -l < "$run/random/episodes.jsonl")" -eq 12 ] || { echo "expected 12 records"; exit 1; }
head -5 "$run/random/episodes.jsonl" > "$work/first5"
cp "$work/first5" "$run/random/episodes.jsonl"       # as if killed after five
bash "$root/scripts/committed-run.sh" save "$run" "$committed"
if grep -rq "$root" "$committed"; then echo "a saved file names this checkout's path"; exit 1; fi
grep -q '\$NAVBENCH_ROOT' "$committed/random/config.yaml" || { echo "config.yaml lost its paths"; exit 1; }
[ "$(gzip -dc "$committed/random/episodes.jsonl.gz" | wc -l)" -eq 5 ] || { echo "saved records"; exit 1; }
cp "$run/random/config.yaml" "$work/config.yaml"
rm -rf "$run"
bash "$root/scripts/committed-run.sh" restore "$committed" "$run"
cmp "$run/random/config.yaml" "$work/config.yaml" || { echo "restored config.yaml differs"; exit 1; }
eval_run --resume
[ "$(wc -l < "$run/random/episodes.jsonl")" -eq 12 ] || { echo "the resume did not finish the run"; exit 1; }
cmp <(head -5 "$run/random/episodes.jsonl") "$work/first5" || { echo "the restored records changed"; exit 1; }
# A second restore keeps the longer run here.
out=$(bash "$root/scripts/committed-run.sh" restore "$committed" "$run")
[[ $out == *"kept random: 12 records here, 5 committed"* ]] || { echo "restore overwrote a longer run: $out"; exit 1; }
echo "committed run: saved, restored and resumed"
