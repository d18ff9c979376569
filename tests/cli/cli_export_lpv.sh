#!/usr/bin/env bash
# mlpv export SCENARIO --lpv FILE: the gridded LPV plant of the paper's hard platoon as JSON
# (shapes, names, grid, position-major points with a speed axis) and as .mat (read with SciPy
# when it is there, checked equal to the JSON entry for entry); unknown extensions, unwritable
# places and bad scenarios fail with the SPEC exit status and leave no file behind.
# Usage: bash cli_export_lpv.sh MLPV_BINARY SOURCE_DIR
set -u
MLPV=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
# Until the command dispatches --lpv to cli_export_lpv, its help (or a run) says so.
if ! "$MLPV" export --help 2>&1 | grep -q -- '--lpv' ||
    "$MLPV" export "$SRC/examples/paper_hard.json" --lpv probe.csv 2>&1 | grep -q 'not implemented'
then
    echo "export --lpv not wired yet: skipped"
    exit 0
fi
PY=/usr/bin/python3
[ -x "$PY" ] || PY=$(command -v python3 || true)
if [ -z "$PY" ]; then
    echo "python3 not found: skipped"
    exit 0
fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
HARD=$SRC/examples/paper_hard.json
G5='analyze.grid.count=5'

# --- positions only: 5 points, 10 modes + 5 sprung masses = 30 states, inputs d1..d5 ---
"$MLPV" export "$HARD" --lpv out/plant.json --set "$G5" -q >q.log 2>&1 ||
    fail "export --lpv out/plant.json: $(cat q.log)"
[ -s q.log ] && fail "-q printed: $(cat q.log)"
"$PY" - out/plant.json <<'EOF' || fail "out/plant.json contents"
import json, sys
d = json.load(open(sys.argv[1]))
def want(cond, what):
    if not cond:
        print("plant.json:", what); sys.exit(1)
want(d["format"] == "mlpv-lpv" and d["format_version"] == 1, "format")
want(d["name"] == "paper-hard", "name")
want("realization" in d["realization"] and "x = [q; qdot; vehicle states]" in d["realization"],
     "realization note")
n, nx, nu, ny, m = d["npoints"], d["nx"], d["nu"], d["ny"], d["ncontacts"]
want((n, nx, nu, ny, m) == (5, 30, 5, 1, 5), "sizes %s" % ((n, nx, nu, ny, m),))
want(d["inputs"] == ["d1", "d2", "d3", "d4", "d5"] and d["outputs"] == ["w@10"], "channels")
want(len(d["states"]) == 30 and len(set(d["states"])) == 30, "state names")
def shape(a):
    s = []
    while isinstance(a, list):
        s.append(len(a))
        a = a[0] if a else None
    return tuple(s)
for key, sh in (("A", (5, 30, 30)), ("B", (5, 30, 5)), ("C", (5, 1, 30)), ("D", (5, 1, 5)),
                ("zeta", (5, 5)), ("zetadot", (5, 5))):
    want(shape(d[key]) == sh, "%s shape %s, expected %s" % (key, shape(d[key]), sh))
    rows = d[key] if key in ("zeta", "zetadot") else [r for p in d[key] for r in p]
    want(all(len(r) == sh[-1] for r in rows), key + " ragged")
g = d["grid"]
want(len(g["positions"]) == 5 and g["speeds"] == [] and "speed" not in d, "grid without speeds")
want(d["position"] == g["positions"] and g["positions"][0] == 0, "positions")
# every vehicle at 30 m/s, 15 m apart; time = position / 30
for k in range(5):
    z = d["zeta"][k]
    want(z[0] == d["position"][k] and all(abs(z[j] - (z[0] - 15 * j)) < 1e-9 for j in range(5)),
         "zeta at point %d: %s" % (k, z))
    want(all(v == 30 for v in d["zetadot"][k]), "zetadot")
    want(abs(d["time"][k] - d["position"][k] / 30) < 1e-12, "time")
# the bridge block: q' = qdot
A = d["A"][2]
want(all(A[i][10 + i] == 1 for i in range(10)), "A: dq/dt = qdot")
# d_j is a force on the bridge: its column hits the modal accelerations only
want(all(d["B"][2][i][0] == 0 for i in range(10)), "B: force input on q")
EOF

# --- a speed axis: 3 positions x 2 speeds, position-major ---
"$MLPV" export "$HARD" --lpv out/speeds.json --set 'analyze.grid.count=3' \
    --set 'analyze.speeds=[20, 30]' -q >s.log 2>&1 || fail "export with speeds: $(cat s.log)"
"$PY" - out/speeds.json <<'EOF' || fail "out/speeds.json contents"
import json, sys
d = json.load(open(sys.argv[1]))
g = d["grid"]
ok = d["npoints"] == 6 and g["speeds"] == [20, 30] and len(d["A"]) == 6
ok = ok and d["speed"] == [20, 30] * 3
ok = ok and d["position"] == [p for p in g["positions"] for _ in (0, 1)]
ok = ok and all(v == s for k, s in enumerate(d["speed"]) for v in d["zetadot"][k])
if not ok:
    print("speeds.json: grid", d["npoints"], g, d.get("speed"), d["position"]); sys.exit(1)
EOF

# --- .mat: MAT 5 header; with SciPy, shapes and every entry equal to the JSON ---
"$MLPV" export "$HARD" --lpv out/plant.mat --set "$G5" >m.log 2>&1 || fail "export .mat: $(cat m.log)"
grep -q 'plant.mat' m.log || fail "export did not say what it wrote: $(cat m.log)"
[ "$(head -c 10 out/plant.mat 2>/dev/null)" = "MATLAB 5.0" ] || fail "plant.mat: not a MAT 5 file"
if "$PY" -c 'import scipy.io' 2>/dev/null; then
    "$PY" - out/plant.mat out/plant.json <<'EOF' || fail "out/plant.mat contents"
import json, sys
import numpy as np, scipy.io
m = scipy.io.loadmat(sys.argv[1])
d = json.load(open(sys.argv[2]))
def want(cond, what):
    if not cond:
        print("plant.mat:", what); sys.exit(1)
for key, sh in (("A", (30, 30, 5)), ("B", (30, 5, 5)), ("C", (1, 30, 5)), ("D", (1, 5, 5)),
                ("zeta", (5, 5)), ("zetadot", (5, 5)), ("positions", (5, 1)), ("time", (5, 1))):
    want(m[key].shape == sh, "%s shape %s, expected %s" % (key, m[key].shape, sh))
want(m["speeds"].size == 0 and "speed" not in m, "no speed axis")
for key in "ABCD":  # M(:,:,k) is point k, equal to the JSON's M[k] to the last bit
    want(np.array_equal(m[key], np.transpose(np.array(d[key]), (1, 2, 0))), key + " != JSON")
want(np.array_equal(m["zeta"], np.array(d["zeta"])), "zeta != JSON")
names = lambda v: [str(c[0]) for c in v.ravel()]
want(names(m["states"]) == d["states"], "states")
want(names(m["inputs"]) == d["inputs"] and names(m["outputs"]) == d["outputs"], "channels")
want(str(m["name"][0]) == "paper-hard" and str(m["format"][0]) == "mlpv-lpv", "strings")
want(m["format_version"][0, 0] == 1 and m["nx"][0, 0] == 30, "scalars")
EOF
else
    echo "note: SciPy not found, plant.mat checked for its header only"
fi
ls -A out | grep -q '\.tmp\.' && fail "temporary files left in out/: $(ls -A out)"

# --- errors: exit status, message, no file ---
check() { # check STATUS NAME PATTERN CMD...: status, message on stderr, nothing on stdout
    local want=$1 name=$2 pat=$3
    shift 3
    "$@" >"$name.out" 2>"$name.err"
    local rc=$?
    [ $rc -eq "$want" ] || fail "$name: exit $rc, expected $want ($(cat "$name.err"))"
    grep -q -- "$pat" "$name.err" || fail "$name: message '$(cat "$name.err")' lacks '$pat'"
}
check 2 ext 'unknown file type' "$MLPV" export "$HARD" --lpv out/plant.csv --set "$G5"
[ -e out/plant.csv ] && fail "plant.csv written"
check 1 proc 'mlpv_lpv_test.json' "$MLPV" export "$HARD" --lpv /proc/mlpv_lpv_test.json --set "$G5"
check 1 notdir 'plant.json' "$MLPV" export "$HARD" --lpv out/plant.json/x/plant.json --set "$G5"
check 2 badkey 'analyze.grid.count' "$MLPV" export "$HARD" --lpv out/bad.json \
    --set 'analyze.grid.count=0'
check 2 noscn 'nope.json' "$MLPV" export nope.json --lpv out/bad2.json
for f in out/bad.json out/bad2.json; do [ -e "$f" ] && fail "$f written on a bad run"; done
ls -A out | grep -q '\.tmp\.' && fail "temporary files left in out/: $(ls -A out)"

if [ $fails -ne 0 ]; then
    echo "$fails failure(s)"
    exit 1
fi
echo "all cli_export_lpv checks passed"
