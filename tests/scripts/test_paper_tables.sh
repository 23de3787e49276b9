#!/usr/bin/env bash
# scripts/paper-tables.sh on the quick preset (one episode a split, rows
# random and bc_gru): stopped by TERM during bc_gru it exits 143 with the
# records so far saved and a table.md that counts them; run again from an
# empty run directory, as on a fresh clone, it restores them, finishes the
# run without redoing them, and its table.md cites bc_gru's model by the
# hash the evaluator recorded. Args: NAVBENCH.
set -euo pipefail
navbench=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "paper-tables: $*"; [ -f "$work/log" ] && tail -20 "$work/log"; exit 1; }
export NAVBENCH=$navbench RUN=$work/run COMMITTED=$work/committed DATA=$work/data
export AGENTS=random,bc_gru LIMIT=1 THREADS=1 BATCH=1 COMPUTE_THREADS=1
records() { if [ -f "$1" ]; then wc -l < "$1"; else echo 0; fi; }
gz_records() { if [ -f "$1" ]; then gzip -dc "$1" | wc -l; else echo 0; fi; }

bash "$root/scripts/paper-tables.sh" 1 quick > "$work/log" 2>&1 &
pid=$!
until [ "$(records "$RUN/bc_gru/episodes.jsonl")" -ge 1 ]; do
  kill -0 "$pid" 2> /dev/null || fail "ended before bc_gru's first record"
  sleep 0.1
done
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" -eq 143 ] || fail "a TERM gave exit status $rc, not 143"
k=$(gz_records "$COMMITTED/bc_gru/episodes.jsonl.gz")
[ "$k" -ge 1 ] && [ "$k" -lt 6 ] || fail "saved $k of bc_gru's 6 records"
[ "$(gz_records "$COMMITTED/random/episodes.jsonl.gz")" -eq 6 ] || fail "random's 6 records were not saved"
grep -q "; $((k + 6)) episode records so far" "$COMMITTED/table.md" || fail "table.md does not count $((k + 6)) records"
grep -q '^| Straight | random |' "$COMMITTED/table.md" || fail "table.md has no random row"
gzip -dc "$COMMITTED/bc_gru/episodes.jsonl.gz" > "$work/saved"

rm -rf "$RUN"  # a fresh clone has only the committed records
bash "$root/scripts/paper-tables.sh" 1 quick > "$work/log" 2>&1 || fail "the resumed run failed"
grep -q "restored bc_gru: $k records" "$work/log" || fail "bc_gru's records were not restored"
[ "$(records "$RUN/bc_gru/episodes.jsonl")" -eq 6 ] || fail "the resume did not finish bc_gru"
cmp <(head -"$k" "$RUN/bc_gru/episodes.jsonl") "$work/saved" || fail "the restored records changed"
provenance=$RUN/bc_gru/provenance.json
grep -q '"episodes_already_done": '"$k" "$provenance" || fail "the resume redid finished episodes"
hash=$(grep -o '"fnv1a64": "[0-9a-f]*"' "$provenance" | head -1 | cut -d'"' -f4)
grep -qx "models: bc_gru-cpu $hash" "$COMMITTED/table.md" || fail "table.md does not cite bc_gru-cpu $hash"
grep -q '; 12 episode records so far' "$COMMITTED/table.md" || fail "table.md does not count 12 records"
grep -q '^| Curved | bc_gru |' "$COMMITTED/table.md" || fail "table.md has no bc_gru row"
echo "paper-tables: stopped with $k of bc_gru's records, resumed from them to 12"
