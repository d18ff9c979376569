#!/usr/bin/env bash
# An interrupted run leaves no temporary file and the earlier results as they were
# (hardening issue, item 6): SIGTERM while simulate writes a large simulate.csv (its
# .simulate.csv.tmp.XXXXXX half written), SIGINT while it simulates. Before, the half-written
# temporary file stayed (686 MB once). The signal still ends the process (exit 128 + N).
# Usage: bash cli_interrupt.sh MLPV_BINARY SOURCE_DIR
set -u
MLPV=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
EX="$SRC/examples/paper_hard.json"

"$MLPV" simulate "$EX" -o D -q --set simulate.output_step=0.01 || fail "first run: exit $?"
before=$(cd D && md5sum simulate.csv simulate.json simulate.png 2>/dev/null)

set -m # job control: a background job of a script would otherwise ignore SIGINT
# --- SIGTERM while simulate.csv is being written (3.7e5 rows, ~86 MB) ---
"$MLPV" simulate "$EX" -o D -q --no-plots --set simulate.output_step=1e-5 2>term.err &
pid=$!
seen=0
for _ in $(seq 1 1200); do # up to 120 s for the simulation to end and the writing to start
    if ls -A D | grep -q '^\.simulate\.csv\.tmp\.'; then seen=1; break; fi
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
done
[ "$seen" -eq 1 ] || fail "no temporary simulate.csv seen while the run wrote it"
sleep 0.1
kill -TERM "$pid" 2>/dev/null
wait "$pid"
rc=$?
echo "SIGTERM while writing: exit $rc, left: $(ls -A D | tr '\n' ' ')"
[ "$rc" -eq 143 ] || fail "SIGTERM: exit $rc, expected 143 (the run had ended?)"
ls -A D | grep -q '\.tmp\.' && fail "SIGTERM: temporary files left: $(ls -A D)"
[ "$(cd D && md5sum simulate.csv simulate.json simulate.png 2>/dev/null)" = "$before" ] ||
    fail "SIGTERM: the earlier results changed"

# --- SIGINT while simulating: nothing written, nothing left ---
"$MLPV" simulate "$EX" -o D -q --set simulate.output_step=1e-5 2>int.err &
pid=$!
sleep 1
kill -INT "$pid" 2>/dev/null
wait "$pid"
rc=$?
echo "SIGINT while simulating: exit $rc"
[ "$rc" -eq 130 ] || fail "SIGINT: exit $rc, expected 130"
ls -A D | grep -q '\.tmp\.' && fail "SIGINT: temporary files left: $(ls -A D)"
[ "$(cd D && md5sum simulate.csv simulate.json simulate.png 2>/dev/null)" = "$before" ] ||
    fail "SIGINT: the earlier results changed"

if [ "$fails" -ne 0 ]; then
    echo "$fails failure(s)"
    exit 1
fi
echo "all passed"
