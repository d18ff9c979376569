#!/usr/bin/env bash
# An interrupted run leaves no temporary file and the earlier results as they were
# (hardening issue, item 6): SIGTERM while simulate writes a large simulate.csv (its
# .simulate.csv.tmp.XXXXXX half written in the run's staging folder D/.mlpv-run.XXXXXX),
# SIGINT while it simulates. Neither leaves the staging folder. Before, the half-written
# temporary file stayed (686 MB once). The signal still ends the process (exit 128 + N).
# Usage: bash cli_interrupt.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
EX="$SRC/examples/paper_hard.json"

"$MLPV" simulate "$EX" -o D -q --set simulate.output_step=0.01 || fail "first run: exit $?"
before=$(cd D && md5sum simulate.csv simulate.json simulate.png 2>/dev/null)

# stop_and_check SIG STATUS WHEN: send SIG to $pid, then: it ended by the signal, no
# temporary file is left in D, and the earlier results are byte for byte as they were
stop_and_check() {
    kill -"$1" "$pid" 2>/dev/null
    wait "$pid"
    local rc=$?
    echo "SIG$1 $3: exit $rc, left: $(ls -A D | tr '\n' ' ')"
    [ "$rc" -eq "$2" ] || fail "SIG$1: exit $rc, expected $2 (had the run ended?)"
    ls -A D | grep -q '\.tmp\.\|\.mlpv-run\.' && fail "SIG$1: temporary files left: $(ls -A D)"
    [ "$(cd D && md5sum simulate.csv simulate.json simulate.png 2>/dev/null)" = "$before" ] ||
        fail "SIG$1: the earlier results changed"
}

set -m # job control: a background job of a script would otherwise ignore SIGINT
# --- SIGTERM while simulate.csv is being written (3.7e5 rows, ~86 MB) ---
"$MLPV" simulate "$EX" -o D -q --no-plots --set simulate.output_step=1e-5 2>term.err &
pid=$!
seen=0
# up to 120 s for the simulation to end and the writing to start; the file is written in
# ~0.1-0.2 s now (on two threads): look often and stop the run at once
for _ in $(seq 1 12000); do
    if ls -A D/.mlpv-run.* 2>/dev/null | grep -q '^\.simulate\.csv\.tmp\.'; then seen=1; break; fi
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.01
done
[ "$seen" -eq 1 ] || fail "no temporary simulate.csv seen while the run wrote it"
stop_and_check TERM 143 "while writing"

# --- SIGINT while simulating: nothing written, nothing left ---
"$MLPV" simulate "$EX" -o D -q --set simulate.output_step=1e-5 2>int.err &
pid=$!
# the staging folder is made just before the integration starts; the whole run takes
# 0.7-0.9 s now, so a fixed second could miss it
for _ in $(seq 1 1000); do
    ls -d D/.mlpv-run.* >/dev/null 2>&1 && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.01
done
stop_and_check INT 130 "while simulating"

finish
