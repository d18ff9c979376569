#!/usr/bin/env bash
# mlpv analyze FILE on mlpv-lpv files (SPEC "Generic LPV systems"):
#  - examples/lpv_grid_analysis.json (format 2, LPVTools' LPV Analysis demo with |delta'| <= 0.2
#    and the basis [1, d, d^2, d^3]): l2gain certified with gamma between the exact lower bound
#    of a ramp motion (0.17608, tests/lpv/test_lpvnorm.c) and the exact upper bound beta = 0.2
#    of this system (H u = G(delta' G u));
#  - format 1 as mlpv export writes it (.json and .mat of the paper's hard platoon on 5 points):
#    both give the same analyze.csv, and its frozen abscissa and H-infinity norms are those of
#    mlpv analyze on the scenario itself (relative 1e-6: both norms to 1e-7);
#  - bad files and flags: exit 2 with a message naming the file and what is wrong.
# Usage: bash cli_analyze_lpv.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
PY=$(command -v python3 || true)

"$MLPV" analyze "$SRC/examples/lpv_grid_analysis.json" -o ga >ga.out 2>&1 || fail "grid analysis example: exit $?"
grep -q 'l2gain certified' ga.out || fail "l2gain not certified: $(cat ga.out)"
if [ -n "$PY" ]; then
    "$PY" - ga/certificate.json <<'PYEOF' || fail "grid analysis gamma"
import json, sys
d = json.load(open(sys.argv[1]))
g = d["l2gain"]["gamma"]
print("lpv_grid_analysis: gamma", g)
assert 0.17608 <= g <= 0.2, g
assert d["cqlf"]["status"] == "certified" and d["parameters"][0]["rate"] == [-0.2, 0.2]
PYEOF
fi
head -1 ga/analyze.csv | grep -q '^"delta",abscissa,min_damping,h2,hinf,hinf_freq,lyap$' || fail "analyze.csv header: $(head -1 ga/analyze.csv)"
[ "$(wc -l <ga/analyze.csv)" -eq 11 ] || fail "analyze.csv rows"

HARD=$SRC/examples/paper_hard.json
"$MLPV" export "$HARD" --set analyze.grid.count=5 --lpv hard.json -q || fail "export json"
"$MLPV" export "$HARD" --set analyze.grid.count=5 --lpv hard.mat -q || fail "export mat"
"$MLPV" analyze hard.json -o j -q || fail "analyze hard.json: exit $?"
"$MLPV" analyze hard.mat -o m -q || fail "analyze hard.mat: exit $?"
cmp -s j/analyze.csv m/analyze.csv || fail "json and mat analyses differ"
"$MLPV" analyze "$HARD" --set analyze.grid.count=5 -o sc -q || fail "analyze scenario"
if [ -n "$PY" ]; then
    "$PY" - j/analyze.csv sc/analyze.csv <<'PYEOF' || fail "format 1 against the scenario's own analysis"
import csv, sys, math
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) == 5, (len(a), len(b))
for x, y in zip(a, b):
    assert float(x["position"]) == float(y["position"])
    for key in ("abscissa", "hinf"):
        u, v = float(x[key]), float(y[key])
        assert abs(u - v) <= 1e-6 * max(abs(v), 1e-300) or u == v, (key, u, v)
print("format 1: abscissa and H-infinity match the scenario's analysis at 5 points")
PYEOF
fi

# bad input: exit 2, the file named, nothing half-written
printf '{"format": "mlpv-lpv", "format_version": 2, "parameters": [{"name": "a", "values": [0, 1]}], "A": [[[-1]], [[-1]]], "B": [[[1]], [[1]]], "C": [[[1]], [[null]]], "D": [[[0]], [[0]]]}' >bad_null.json
printf '{"format": "mlpv-lpv", "format_version": 2, "parameters": [{"name": "a", "values": [0, 1' >bad_trunc.json
printf 'not a mat file at all' >bad.mat
for f in bad_null.json bad_trunc.json bad.mat; do
    out=$("$MLPV" analyze "$f" -o out_$f 2>&1)
    rc=$?
    [ $rc -eq 2 ] || fail "$f: exit $rc (want 2)"
    echo "$out" | grep -q "$f" || fail "$f: message does not name the file: $out"
    [ ! -e "out_$f/analyze.csv" ] || fail "$f: analyze.csv written"
done
"$MLPV" analyze bad_null.json 2>&1 | grep -q 'C at point 2 (a = 1)' || fail "null entry not located"
"$MLPV" analyze "$SRC/examples/lpv_grid_analysis.json" --set a=1 >/dev/null 2>&1
[ $? -eq 2 ] || fail "--set on an LPV file accepted"
"$MLPV" analyze "$SRC/examples/lpv_grid_analysis.json" --compute eig,bogus -o x >/dev/null 2>&1
[ $? -eq 2 ] || fail "--compute bogus accepted"
"$MLPV" analyze "$HARD" --compute eig -o x >/dev/null 2>&1
[ $? -eq 2 ] || fail "--compute on a scenario accepted"
"$MLPV" analyze "$SRC/examples/lpv_grid_analysis.json" --compute eig -o e -q || fail "--compute eig"
[ ! -e e/certificate.json ] || fail "--compute eig wrote certificate.json"

finish
