#!/usr/bin/env bash
# Kill and resume, many times: `navbench eval` runs once uninterrupted, then
# again SIGKILLed --kills times at random moments (a random number of records
# in, plus a random fraction of an episode; every fourth kill lands during
# start-up, while scenes load) and resumed each time. The resumed run's
# records must equal the uninterrupted run's (wall times aside), with no
# record lost or written twice. With --train, `navbench train bc_gru --preset
# quick` is killed after its first checkpoint and resumed too: the model must
# say it resumed and must evaluate.
#
# Usage: scripts/kill-resume.sh [--preset paper] [--kills 20] [--agent oracle]
#          [--limit N] [--threads 2] [--build DIR] [--work DIR] [--seed S] [--train]
# Prints one JSON object on stdout; exits non-zero on any mismatch.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
preset=paper kills=20 agent=oracle limit=0 threads=2 build=$root/build work=/tmp/navbench-kill-resume seed=1 train=0
while [ $# -gt 0 ]; do
  case $1 in
    --preset) preset=$2; shift 2 ;;
    --kills) kills=$2; shift 2 ;;
    --agent) agent=$2; shift 2 ;;
    --limit) limit=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --train) train=1; shift ;;
    *) echo "kill-resume: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
nb=$build/apps/navbench
py=/usr/bin/python3
[ -x "$nb" ] || { echo "kill-resume: no navbench at $nb (build first)" >&2; exit 2; }
RANDOM=$seed
mkdir -p "$work"
log() { echo "kill-resume: $*" >&2; }
lines() { if [ -f "$1" ]; then wc -l < "$1"; else echo 0; fi; }

# The preset's data (made once, reused).
data=$work/data
"$nb" bench eval --agent oracle --preset "$preset" --data "$data" --limit 1 --threads "$threads" --json > /dev/null
episodes=$(ls -d "$data"/episodes/"$preset"-s0-n* | head -1)
args=(eval --agent "$agent" --episodes "$episodes" --scenes "$data/scenes" --limit "$limit" --threads "$threads"
      --progress quiet)

ref=$work/ref killed=$work/killed
rm -rf "$ref" "$killed"
t0=$(date +%s.%N)
"$nb" "${args[@]}" --out "$ref" > /dev/null
ref_seconds=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN { printf "%.2f", a - b }')
total=$(lines "$ref/episodes.jsonl")
log "uninterrupted: $total episodes in ${ref_seconds}s"
per_episode_ms=$(awk -v s="$ref_seconds" -v n="$total" 'BEGIN { printf "%d", 1000 * s / n }')

# Each kill waits for a random number of new records (at most an even share
# of what is left, so work remains for the last kill), then a random part of
# an episode more.
done_kills=0 startup_kills=0 sessions=0
t0=$(date +%s.%N)
while [ "$done_kills" -lt "$kills" ]; do
  resume=()
  [ -d "$killed" ] && resume=(--resume)
  "$nb" "${args[@]}" --out "$killed" "${resume[@]}" > /dev/null 2>> "$work/killed.err" &
  pid=$!
  sessions=$((sessions + 1))
  have=$(lines "$killed/episodes.jsonl")
  r=$((RANDOM % 1000))  # drawn here: $RANDOM in a $(...) subshell is not the seeded sequence
  if [ $((done_kills % 4)) -eq 3 ]; then
    sleep "0.$(printf '%03d' "$r")"  # during start-up
    startup=1
  else
    span=$(( (total - have) / (kills - done_kills + 1) ))
    target=$((have + 1 + RANDOM % (span > 1 ? span : 1)))
    while kill -0 "$pid" 2> /dev/null && [ "$(lines "$killed/episodes.jsonl")" -lt "$target" ]; do sleep 0.01; done
    sleep "$(awk -v ms="$per_episode_ms" -v r="$r" 'BEGIN { printf "%.3f", ms * r / 1e6 }')"
    startup=0
  fi
  kill -9 "$pid" 2> /dev/null || true
  rc=0
  wait "$pid" 2> /dev/null || rc=$?
  if [ "$rc" -eq 137 ]; then
    done_kills=$((done_kills + 1))
    startup_kills=$((startup_kills + startup))
    log "kill $done_kills/$kills at $(lines "$killed/episodes.jsonl")/$total records"
  elif [ "$rc" -eq 0 ]; then
    log "the run finished before kill $((done_kills + 1)); $done_kills kills done"
    break
  else
    log "the run failed with status $rc (see $work/killed.err)"
    exit 1
  fi
done
"$nb" "${args[@]}" --out "$killed" --resume > /dev/null 2>> "$work/killed.err"
sessions=$((sessions + 1))
killed_seconds=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN { printf "%.2f", a - b }')

# Same records, each once. The raw file is read: a duplicate the reader would
# drop still counts against the run.
"$py" - "$ref/episodes.jsonl" "$killed/episodes.jsonl" "$killed/provenance.json" << 'EOF' > "$work/compare.json"
import json, sys
def records(path):
    out, dup = {}, 0
    with open(path) as f:
        for n, line in enumerate(f, 1):
            r = json.loads(line)
            r.pop("wall_seconds", None)
            k = (r["agent"], r["path_type"], r["difficulty"], r["scene_id"], r["episode_id"])
            dup += k in out
            out[k] = r
    return out, dup
ref, ref_dup = records(sys.argv[1])
got, got_dup = records(sys.argv[2])
missing = [k for k in ref if k not in got]
extra = [k for k in got if k not in ref]
differ = [k for k in ref if k in got and got[k] != ref[k]]
prov = json.load(open(sys.argv[3]))
print(json.dumps({"records": len(ref), "records_after_kills": len(got), "duplicated": got_dup, "missing": len(missing),
                  "extra": len(extra), "different": len(differ), "sessions_in_provenance": 1 + len(prov.get("resumed_sessions", [])),
                  "identical": not (got_dup or missing or extra or differ) and ref_dup == 0}))
EOF
identical=$("$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["identical"])' "$work/compare.json")
cmp -s "$ref/table.csv" "$killed/table.csv" && same_table=true || same_table=false

train_json=null
if [ "$train" = 1 ]; then
  demos=$work/demos
  [ -f "$demos/homes/train_002.glb" ] || "$nb" scenes generate --set train --count 3 --out "$demos/homes" > /dev/null
  [ -f "$demos/shortest/manifest.json" ] ||
    "$nb" demos generate --kind shortest-path --scenes "$demos/homes" --preset quick --out "$demos/shortest" > /dev/null
  model=$work/bc_gru
  rm -rf "$model"
  targs=(train bc_gru --demos "$demos/shortest" --scenes "$demos/homes" --encoder "$root/models/feudalnav-cpu/hlm"
         --preset quick --threads "$threads" --out "$model")
  "$nb" "${targs[@]}" > "$work/train.log" 2>&1 &
  pid=$!
  while kill -0 "$pid" 2> /dev/null && ! ls "$model"/checkpoints/epoch_0001/state.json > /dev/null 2>&1; do sleep 0.05; done
  r=$((RANDOM % 1000))
  sleep "0.$(printf '%03d' "$r")"
  kill -9 "$pid" 2> /dev/null || true
  rc=0
  wait "$pid" 2> /dev/null || rc=$?
  [ "$rc" -eq 137 ] && train_killed=true || train_killed=false
  "$nb" "${targs[@]}" --resume >> "$work/train.log" 2>&1
  printf 'model: %s\n' "$model/model.json" > "$work/bc_gru.yaml"
  "$nb" eval --agent bc_gru --agent-config "$work/bc_gru.yaml" --episodes "$episodes" --scenes "$data/scenes" --limit 1 \
    --threads "$threads" --width 160 --height 120 --progress quiet --out "$work/bc_gru_eval" > /dev/null
  rm -rf "$work/bc_gru_eval"
  train_json=$("$py" -c 'import json,sys; m=json.load(open(sys.argv[1])); print(json.dumps({"killed": sys.argv[2]=="true", "resumed": m["resumed"], "resumed_from_epoch": m["resumed_from_epoch"], "epochs": len(m["history"]), "evaluates": True}))' "$model/model.json" "$train_killed")
fi

"$py" - "$work/compare.json" << EOF
import json
c = json.load(open("$work/compare.json"))
c.update({"preset": "$preset", "agent": "$agent", "kills": $done_kills, "kills_during_startup": $startup_kills,
          "sessions": $sessions, "uninterrupted_seconds": $ref_seconds, "killed_and_resumed_seconds": $killed_seconds,
          "same_table": "$same_table" == "true", "train": json.loads('$train_json')})
print(json.dumps(c, indent=2))
EOF
[ "$identical" = True ] && [ "$same_table" = true ] && [ "$done_kills" -eq "$kills" ] || { log "FAILED"; exit 1; }
if [ "$train" = 1 ]; then
  "$py" -c 'import json,sys; t=json.loads(sys.argv[1]); sys.exit(0 if t["killed"] and t["resumed_from_epoch"] >= 1 else 1)' "$train_json" ||
    { log "FAILED: training was not killed or did not resume"; exit 1; }
fi
