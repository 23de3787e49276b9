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
# COMPUTE_THREADS (per worker; default cores / THREADS); MODELS and
# SIM_CONFIG (reproduce's --models and --sim-config) with NAME, which keeps
# such a run apart (runs/<preset>-table<N>-NAME/, results/<preset>/table<N>-NAME/):
#   NAME=noise AGENTS=nrns MODELS=models/nrns_noise-cpu \
#     SIM_CONFIG=configs/sim/nrns-noise.yaml bash scripts/paper-tables.sh 1 paper   # NRNS w/ noise
# LIMIT (episodes per split), COMMITTED (where records are kept), RUN (the
# run directory) and DATA (homes and episodes; default runs/<preset>-data)
# for trials and tests. A row whose model is still training belongs in a
# later call: a resume refuses a model file whose bytes changed since the
# run began.
set -euo pipefail
[ $# -eq 2 ] || { sed -n '/^set -euo/q;2,$p' "$0" >&2; exit 2; }
table=$1 preset=$2
root=$(cd "$(dirname "$0")/.." && pwd)
navbench=${NAVBENCH:-$root/build/apps/navbench}
cd "$root"
suffix=${NAME:+-$NAME}${LIMIT:+-limit$LIMIT}
run=${RUN:-runs/$preset-table$table$suffix} committed=${COMMITTED:-results/$preset/table$table$suffix}
data=${DATA:-runs/$preset-data}
mkdir -p "$run" "$committed"
save() {
  bash scripts/committed-run.sh save "$run" "$committed"
  local rows=() models
  for d in "$run"/*/; do [ -f "$d/episodes.jsonl" ] && rows+=("${d%/}"); done
  [ ${#rows[@]} -gt 0 ] || return 0
  # The shipped models the rows ran (each row's config.yaml names its model;
  # a row "x+sling" runs x's), by their directory under models/.
  local cited=() real
  real=$(pwd -P)
  for d in "${rows[@]}"; do
    local m
    m=$(sed -n 's/^  model: //p' "$d/config.yaml" | head -1)
    m=${m#"$real/"}
    if [[ $m == models/*/model.json ]] && [ -f "$m" ] && [[ " ${cited[*]-} " != *" $m "* ]]; then cited+=("$m"); fi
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
    echo "made-by: scripts/paper-tables.sh $table $preset (navbench reproduce --table $table --preset $preset --data $data --threads ${THREADS:-2} --batch ${BATCH:-4} --resume${LIMIT:+ --limit $LIMIT}${AGENTS:+ --agents $AGENTS}${COMPUTE_THREADS:+ --compute-threads $COMPUTE_THREADS}${MODELS:+ --models $MODELS}${SIM_CONFIG:+ --sim-config $SIM_CONFIG}, its records restored from and saved to $committed), then navbench table --table $table over its rows; $n episode records so far"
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
OMP_WAIT_POLICY=passive "$navbench" reproduce --table "$table" --preset "$preset" --data "$data" \
  --out "$run" --threads "${THREADS:-2}" --batch "${BATCH:-4}" --progress log --resume ${LIMIT:+--limit "$LIMIT"} \
  ${AGENTS:+--agents "$AGENTS"} ${COMPUTE_THREADS:+--compute-threads "$COMPUTE_THREADS"} \
  ${MODELS:+--models "$MODELS"} ${SIM_CONFIG:+--sim-config "$SIM_CONFIG"} &
pid=$!
trap 'kill -TERM $pid 2> /dev/null; wait $pid; exit 143' TERM
trap 'kill -INT $pid 2> /dev/null; wait $pid; exit 130' INT
wait $pid
