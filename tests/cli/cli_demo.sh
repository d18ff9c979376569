#!/usr/bin/env bash
# mlpv demo: runs, exits 0, prints the table and the three claims (each PASS or FAIL with
# its numbers), writes both runs; the embedded scenarios equal the example files.
# Usage: bash cli_demo.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish

"$MLPV" demo -o "$TMP/demo" >"$TMP/stdout" 2>"$TMP/stderr"
rc=$?
cat "$TMP/stdout"
[ $rc -eq 0 ] || fail "demo: exit $rc: $(cat "$TMP/stderr")"
for claim in '(a) quasi-resonance' '(b) hard vs soft' '(c) hard suspension'; do
    grep -F -- "$claim" "$TMP/stdout" | grep -Eq ': (PASS|FAIL)$' ||
        fail "demo: claim '$claim' not printed with PASS/FAIL"
done
grep -q 'DAF' "$TMP/stdout" || fail "demo: no DAF in the table"
grep -q 'vehicle 5' "$TMP/stdout" || fail "demo: no vehicle 5 in the table"

for c in soft hard; do
    d="$TMP/demo/$c"
    for f in simulate.csv simulate.json simulate.gp positions.gp scenario.json; do
        [ -s "$d/$f" ] || fail "demo: $d/$f missing"
    done
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["max_dynamic_force"]) == 5 and d["DAF"] > 1' \
        "$d/simulate.json" || fail "demo: $d/simulate.json"
    # the embedded scenario is the example file, byte for byte
    "$MLPV" demo --print-scenario $c >"$TMP/$c.json" || fail "demo --print-scenario $c"
    cmp -s "$TMP/$c.json" "$SRC/examples/paper_$c.json" ||
        fail "demo: embedded $c scenario differs from examples/paper_$c.json (regenerate src/cli/demo_scenarios.c)"
    cmp -s "$d/scenario.json" "$SRC/examples/paper_$c.json" || fail "demo: $d/scenario.json differs"
done
[ -s "$TMP/demo/compare.gp" ] || fail "demo: compare.gp missing"
if command -v gnuplot >/dev/null 2>&1; then
    for f in soft/simulate.png hard/simulate.png soft/positions.png compare.png; do
        [ -s "$TMP/demo/$f" ] || fail "demo: $f missing (gnuplot is installed)"
    done
fi
# the written scenario reruns with simulate
"$MLPV" simulate "$TMP/demo/soft/scenario.json" -o "$TMP/rerun" -q --set simulate.output_step=0.01 ||
    fail "simulate on the demo's scenario.json"
# quiet prints nothing
out=$("$MLPV" demo -q -o "$TMP/demo_q" --set simulate.output_step=0.01 2>&1)
[ -z "$out" ] || fail "demo -q printed: $out"
"$MLPV" demo --help | grep -q -- '--print-scenario' || fail "demo --help"

finish
