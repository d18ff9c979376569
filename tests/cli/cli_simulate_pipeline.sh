#!/usr/bin/env bash
# mlpv simulate --threads 2 and 3 make the summary's per-row part and simulate.csv while the
# crossing is integrated (src/io/simulate_pipeline.h); --threads 1 makes them after it (the
# second formulation). simulate.csv must be byte for byte, simulate.json too but
# cpu_seconds, on linear, rail, modal (moving forces), nonlinear and lift-off runs. A run
# whose integration fails (its step budget) leaves the folder as it was.
# Usage: bash cli_simulate_pipeline.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@"

# same NAME SCENARIO [--set ...]: the files of 2 and 3 threads against those of 1
same() {
    local name=$1 file=$2
    shift 2
    for n in 1 2 3; do
        "$MLPV" simulate "$SRC/examples/$file" --no-plots -q --threads $n "$@" -o "$TMP/$name.$n" ||
            { fail "$name --threads $n: exit $?"; return; }
    done
    for n in 2 3; do
        cmp -s "$TMP/$name.1/simulate.csv" "$TMP/$name.$n/simulate.csv" ||
            fail "$name: simulate.csv of --threads $n differs from --threads 1"
        diff -q <(grep -v '"cpu_seconds"' "$TMP/$name.1/simulate.json") \
            <(grep -v '"cpu_seconds"' "$TMP/$name.$n/simulate.json") >/dev/null ||
            fail "$name: simulate.json of --threads $n differs from --threads 1 (but cpu_seconds)"
    done
    grep -q '"cpu_seconds"' "$TMP/$name.1/simulate.json" || fail "$name: no cpu_seconds to leave out"
    echo "ok: $name"
}

same paper_hard paper_hard.json
same train_hslm_a1 train_hslm_a1.json
same long_train train_hslm_a1.json --set simulate.output_step=0.00025
same quarter_car_pothole quarter_car_pothole.json
same two_span_bridge two_span_bridge.json
same rail_hslm rail_hslm.json
same half_car half_car.json
same truck_bilinear_damper_pothole truck_bilinear_damper_pothole.json
same moving_force moving_force.json
# the lift-off case really lifts off (the rows' contact flags change mid-run)
python3 - "$TMP/quarter_car_pothole.2/simulate.json" <<'PY' || fail "quarter_car_pothole: no lift-off"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["solver"]["liftoffs"] >= 1 and d["solver"]["touchdowns"] >= 1, d["solver"]
PY
# the long train is the one of 24k rows (many blocks handed over during the run)
rows=$(($(wc -l <"$TMP/long_train.2/simulate.csv") - 1))
[ "$rows" -gt 20000 ] || fail "long train: $rows rows"

# A failed integration (1000 steps of the ~5300 paper_hard needs: it stops a fifth of the
# way, after rows were handed over) leaves the previous result as it was and nothing else.
keep=$TMP/keep
"$MLPV" simulate "$SRC/examples/paper_hard.json" --no-plots -q -o "$keep" || fail "keep: first run"
before=$(cd "$keep" && ls -A | sort && md5sum simulate.csv simulate.json)
for n in 2 3; do
    "$MLPV" simulate "$SRC/examples/paper_hard.json" --no-plots -q --threads $n \
        --set simulate.max_steps=1000 -o "$keep" 2>"$TMP/err"
    rc=$?
    [ "$rc" -eq 1 ] || fail "failed integration on $n threads: exit $rc, expected 1"
    grep -q "simulation failed: the run took 1000 CVODE steps" "$TMP/err" ||
        fail "failed integration on $n threads: message $(cat "$TMP/err")"
    after=$(cd "$keep" && ls -A | sort && md5sum simulate.csv simulate.json)
    [ "$before" = "$after" ] || fail "failed integration on $n threads changed $keep: $after"
    "$MLPV" simulate "$SRC/examples/paper_hard.json" --no-plots -q --threads $n \
        --set simulate.max_steps=1000 -o "$TMP/fresh$n" 2>/dev/null
    [ -z "$(ls -A "$TMP/fresh$n" 2>/dev/null)" ] || fail "failed integration on $n threads left $(ls -A "$TMP/fresh$n")"
done
echo "ok: failed integration"

finish
