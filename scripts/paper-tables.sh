#!/usr/bin/env bash
# Table 1 or 2 on a preset in a run that outlasts one sitting, kept in git:
#   scripts/paper-tables.sh 1 paper    # every row of configs/table1.yaml, 5,806 episodes a row -> results/paper/table1/
#   scripts/paper-tables.sh 2 medium   # Table 2's 11 rows, 600 episodes a row -> results/medium/table2/
# It restores the committed records into runs/<preset>-table<N>/ (a fresh
# clone has none), continues them with `navbench reproduce --resume`, and
# saves them back when it ends or is interrupted, with table.md and its
# header. Commit results/<preset>/table<N>/ after each sitting.
# Environment: THREADS (2), BATCH (4), NAVBENCH (build/apps/navbench);
# AGENTS (Table 1's rows, comma-separated; default configs/table1.yaml's),
# COMPUTE_THREADS (per worker; default cores / THREADS); LIMIT (episodes per
# split) and COMMITTED (where records are kept) for trials. A row whose model
# is still training (models/ddppo-cpu) belongs in a later call: a resume
# refuses a model file whose bytes changed since the run began.
set -euo pipefail
[ $# -eq 2 ] || { sed -n '2,9p' "$0" >&2; exit 2; }
table=$1 preset=$2
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
cd "$root"
run=runs/$preset-table$table${LIMIT:+-limit$LIMIT} committed=${COMMITTED:-results/$preset/table$table${LIMIT:+-limit$LIMIT}}
mkdir -p "$run" "$committed"
save() {
  bash scripts/committed-run.sh save "$run" "$committed"
  local rows=() models
  for d in "$run"/*/; do [ -f "$d/episodes.jsonl" ] && rows+=("${d%/}"); done
  [ ${#rows[@]} -gt 0 ] || return 0
  # The shipped models of the rows here (a row "x+sling" runs x's model).
  local cited=()
  for d in "${rows[@]}"; do
    local base
    base=$(basename "$d")
    base=${base%%+*}
    if [ -f "models/$base-cpu/model.json" ] && [[ " ${cited[*]-} " != *" models/$base-cpu/model.json "* ]]; then
      cited+=("models/$base-cpu/model.json")
    fi
  done
  models=$(for m in "${cited[@]-}"; do
    [ -n "$m" ] || continue
    printf '%s %s, ' "$(basename "$(dirname "$m")")" "$(/usr/bin/python3 -c "
import sys
h = 0xcbf29ce484222325
for b in open(sys.argv[1], 'rb').read():
    h = ((h ^ b) * 0x100000001b3) & 0xffffffffffffffff
print('%016x' % h)" "$m")"
  done)
  local n
  n=$(cat "$run"/*/episodes.jsonl | wc -l)
  {
    echo "<!-- navbench table"
    echo "made-by: scripts/paper-tables.sh $table $preset (navbench reproduce --table $table --preset $preset --data runs/$preset-data --threads ${THREADS:-2} --batch ${BATCH:-4} --resume${LIMIT:+ --limit $LIMIT}${AGENTS:+ --agents $AGENTS}${COMPUTE_THREADS:+ --compute-threads $COMPUTE_THREADS}, its records restored from and saved to $committed), then navbench table --table $table over its rows; $n episode records so far"
    echo "revision: $(git rev-parse HEAD)"
    echo "models: ${models:-none}" | sed 's/, $//'
    echo "-->"
    "$navbench" table --table "$table" "${rows[@]}" --with-paper
  } > "$committed/table.md.tmp"
  mv "$committed/table.md.tmp" "$committed/table.md"
  echo "paper-tables: $n records saved in $committed"
}
bash scripts/committed-run.sh restore "$committed" "$run"
trap save EXIT
# In the background, so that TERM and INT reach it now (bash defers a trap
# while a foreground child runs) and the records are saved once it stops.
OMP_WAIT_POLICY=passive "$navbench" reproduce --table "$table" --preset "$preset" --data "runs/$preset-data" \
  --out "$run" --threads "${THREADS:-2}" --batch "${BATCH:-4}" --progress log --resume ${LIMIT:+--limit "$LIMIT"} \
  ${AGENTS:+--agents "$AGENTS"} ${COMPUTE_THREADS:+--compute-threads "$COMPUTE_THREADS"} &
pid=$!
trap 'kill -TERM $pid 2> /dev/null; wait $pid; exit 143' TERM
trap 'kill -INT $pid 2> /dev/null; wait $pid; exit 130' INT
wait $pid
