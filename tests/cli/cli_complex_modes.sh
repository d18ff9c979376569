#!/usr/bin/env bash
# bridge.model complex_modes end to end: examples/damped_bridge_complex_modes.json (the
# complex modes of damped_bridge.json's bridge, from a file) simulates and analyzes like
# damped_bridge.json itself; a bad file is reported with file, line and column (exit 2).
# Usage: bash cli_complex_modes.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish

# Largest difference of each column of two CSVs with the same header and rows, relative
# to that column's largest |value| in the second; fails above TOL.
compare() {
    python3 - "$1" "$2" "$3" <<'PY'
import csv, math, sys
a = list(csv.reader(open(sys.argv[1])))
b = list(csv.reader(open(sys.argv[2])))
tol = float(sys.argv[3])
if a[0] != b[0] or len(a) != len(b):
    sys.exit("headers or row counts differ: %s vs %s, %d vs %d" % (a[0], b[0], len(a), len(b)))
worst, where = 0.0, ""
for j, name in enumerate(a[0]):
    va = [float(r[j]) for r in a[1:]]
    vb = [float(r[j]) for r in b[1:]]
    if not all(math.isfinite(v) for v in vb):
        continue
    peak = max(abs(v) for v in vb) or 1.0
    d = max(abs(x - y) for x, y in zip(va, vb)) / peak
    if d > worst:
        worst, where = d, name
print("largest relative difference %.2e (%s)" % (worst, where))
sys.exit(0 if worst <= tol else 1)
PY
}

EX=$SRC/examples/damped_bridge_complex_modes.json
REF=$SRC/examples/damped_bridge.json

# --- simulate: the same histories as the damper model. Tolerance 1e-4 of each column's
# peak: the file's spline error is ~1e-7, the rest is the integrator's default tolerance
# (peaks to 4 digits); measured 1.4e-5 (accelerations), 8e-6 (forces), 2e-7 (deflections).
"$MLPV" simulate "$EX" -o sim -q || fail "simulate $EX"
"$MLPV" simulate "$REF" -o ref -q || fail "simulate $REF"
compare sim/simulate.csv ref/simulate.csv 1e-4 || fail "simulate: complex_modes file vs dampers"

# --- analyze: frozen abscissas, damping and norms; tolerance 1e-5 relative (measured 1.6e-7:
# the interpolation error of the coupling vectors, ~1e-7)
"$MLPV" analyze "$EX" -o an -q || fail "analyze $EX"
"$MLPV" analyze "$REF" -o anref -q || fail "analyze $REF"
compare an/analyze.csv anref/analyze.csv 1e-5 || fail "analyze: complex_modes file vs dampers"

# --- synthesis on the complex-mode bridge: a velocity feedback at 5 m, tuned for the worst
# frozen H-infinity norm d -> w@10 (measured: 1.254e-6 -> 6.418e-8 at gain 4.97e6, inside
# the bounds); the same tuning on damped_bridge.json (the same continuum built from
# dampers) gives the same objective to 1e-4 and gain to 1e-3 (the optimum is flat)
TUNE='tune={"structure":{"law":"velocity_feedback","sensor":5,"bounds":{"gain":[0,5e6]}},"objective":{"type":"hinf_max","inputs":["d"],"outputs":["w@10"]},"grid":{"from":0,"to":20,"count":9},"max_evals":25}'
"$MLPV" tune "$EX" -o tu -q --set "$TUNE" || fail "tune $EX"
"$MLPV" tune "$REF" -o turef -q --set "$TUNE" || fail "tune $REF"
python3 - tu turef <<'PY' || fail "tune: complex_modes file vs dampers"
import json, sys
a, b = (json.load(open(d + "/tune.json")) for d in sys.argv[1:3])
assert a["objective"]["tuned"] < 0.5 * a["objective"]["passive"], a["objective"]
for k in ("passive", "tuned"):
    x, y = a["objective"][k], b["objective"][k]
    assert abs(x - y) <= 1e-4 * abs(y), (k, x, y)
g, h = a["parameters"]["gain"], b["parameters"]["gain"]
assert abs(g - h) <= 1e-3 * abs(h), (g, h)
PY

# --- a bad file: exit 2, the message names the scenario key, the file, line and column
cp "$SRC/examples/damped_bridge_complex_modes.json" bad.json
sed 's/^2,-\([0-9.]*\),/2,\1,/' "$SRC/examples/damped_bridge_complex_modes.csv" \
    >damped_bridge_complex_modes.csv
"$MLPV" simulate bad.json -o bad -q 2>bad.err
rc=$?
[ $rc -eq 2 ] || fail "bad file: exit $rc, expected 2"
grep -q 'bridge.file: .*damped_bridge_complex_modes.csv:10:3: mode 2: lambda_re must be < 0' bad.err ||
    fail "bad file: message: $(cat bad.err)"
[ -e bad ] && fail "bad file: output written"

finish
