#!/usr/bin/env bash
# mlpv simulate on every example: exit status, simulate.csv columns and rows,
# simulate.json contents, plots and scripts, the default and reused output folder.
# Usage: bash cli_simulate.sh MLPV_BINARY SOURCE_DIR
set -u
MLPV=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
have_gnuplot=0
command -v gnuplot >/dev/null 2>&1 && have_gnuplot=1

# csv_check DIR HEADER_PREFIX ROWS: the header starts with HEADER_PREFIX (SPEC order:
# t, w@X..., W1..Wm) and there are ROWS data rows.
csv_check() {
    local dir=$1 prefix=$2 rows=$3
    local header
    header=$(head -n 1 "$dir/simulate.csv")
    case "$header" in
        "$prefix" | "$prefix",*) ;;
        *) fail "$dir/simulate.csv header '$header' does not start with '$prefix'" ;;
    esac
    local n
    n=$(($(wc -l <"$dir/simulate.csv") - 1))
    [ "$n" -eq "$rows" ] || fail "$dir/simulate.csv has $n rows, expected $rows"
    # every row has as many fields as the header
    awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$dir/simulate.csv" ||
        fail "$dir/simulate.csv: rows with a different number of fields than the header"
}

# json_check DIR NPOINTS NCONTACTS: simulate.json parses and has the SPEC keys.
json_check() {
    python3 - "$1/simulate.json" "$2" "$3" <<'EOF' || fail "$1/simulate.json: see above"
import json, sys
d = json.load(open(sys.argv[1]))
npts, m = int(sys.argv[2]), int(sys.argv[3])
for k in ("max_w", "max_dynamic_force", "DAF", "solver", "name"):
    assert k in d, "missing key " + k
assert len(d["max_w"]) == npts and all(k.startswith("w@") for k in d["max_w"]), d["max_w"]
assert len(d["max_dynamic_force"]) == m, d["max_dynamic_force"]
assert isinstance(d["DAF"], float) and d["DAF"] > 0, d["DAF"]
for k in ("steps", "rhs_evals", "jac_evals", "events", "liftoffs", "touchdowns", "cpu_seconds"):
    assert k in d["solver"], "solver." + k
EOF
}

files_check() {
    local dir=$1 f
    for f in simulate.csv simulate.json simulate.gp positions.gp; do
        [ -s "$dir/$f" ] || fail "$dir/$f missing or empty"
    done
    if [ $have_gnuplot = 1 ]; then
        for f in simulate.png positions.png; do
            [ -s "$dir/$f" ] || fail "$dir/$f missing (gnuplot is installed)"
        done
    fi
    if ls -A "$dir" | grep -q '\.tmp\.'; then fail "$dir: temporary files left behind"; fi
}

rows() { python3 -c "import math; print(int(math.floor(($1) / ($2) + 1e-9)) + 1)"; }

# name | header prefix | duration (s) | points | contacts
cases=(
    "paper_soft|t,w@5,w@10,w@15,W1,W2,W3,W4,W5|80/30+1|3|5"
    "paper_hard|t,w@5,w@10,w@15,W1,W2,W3,W4,W5|80/30+1|3|5"
    "moving_force|t,w@5,w@10,w@15,W1|2.0|3|1"
    "quarter_car_pothole|t,w@5,w@10,w@15,W1|20/20+1|3|1"
    "iso_road_class_c|t,w@7.5,w@15,w@22.5,W1|50/25+1|3|1"
)
for c in "${cases[@]}"; do
    IFS='|' read -r name prefix dur np m <<<"$c"
    out="$TMP/$name"
    "$MLPV" simulate "$SRC/examples/$name.json" -o "$out" --set simulate.output_step=0.01 -q \
        >"$TMP/$name.stdout" 2>"$TMP/$name.stderr"
    rc=$?
    if [ $rc -ne 0 ]; then
        fail "$name: exit $rc: $(cat "$TMP/$name.stderr")"
        continue
    fi
    [ -s "$TMP/$name.stdout" ] && fail "$name: -q printed: $(head -c 200 "$TMP/$name.stdout")"
    csv_check "$out" "$prefix" "$(rows "$dur" 0.01)"
    json_check "$out" "$np" "$m"
    files_check "$out"
    echo "ok: $name"
done

# Every other example runs too (the issue: "a test that runs every example"): exit 0, a
# CSV that starts with t and a bridge column, a summary that parses.
for f in "$SRC"/examples/*.json; do
    name=$(basename "$f" .json)
    case " paper_soft paper_hard moving_force quarter_car_pothole iso_road_class_c " in
    *" $name "*) continue ;;
    esac
    grep -q '"simulate"\|"vehicles"' "$f" || continue
    out="$TMP/any_$name"
    if ! "$MLPV" simulate "$f" -o "$out" --set simulate.output_step=0.01 -q >/dev/null 2>"$TMP/any_$name.err"; then
        fail "$name: exit $?: $(head -c 300 "$TMP/any_$name.err")"
        continue
    fi
    head -1 "$out/simulate.csv" | grep -q '^t,w@' || fail "$name: simulate.csv header: $(head -1 "$out/simulate.csv")"
    python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$out/simulate.json" || fail "$name: simulate.json"
    echo "ok: $name (any example)"
done

# Validation through the whole chain: Fryba's undamped moving force at alpha = 0.25,
# 10 modes, has a midspan DAF of 1.25788 (modal series); default output step 1 ms.
out="$TMP/fryba"
if "$MLPV" simulate "$SRC/examples/moving_force.json" -o "$out" -q; then
    python3 - "$out/simulate.json" <<'EOF' || fail "moving_force DAF"
import json, sys
d = json.load(open(sys.argv[1]))
assert abs(d["DAF"] - 1.25788) < 2e-3, d["DAF"]
assert all(v == 0 for v in d["max_dynamic_force"].values()), d["max_dynamic_force"]
EOF
    csv_check "$out" "t,w@5,w@10,w@15,W1" 2001
    echo "ok: moving force DAF"
else
    fail "moving_force at the default output step"
fi

# The pothole makes the tyre leave the road (unilateral contact).
python3 - "$TMP/quarter_car_pothole/simulate.json" <<'EOF' || fail "pothole lift-off"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["solver"]["liftoffs"] >= 1 and d["solver"]["touchdowns"] >= 1, d["solver"]
assert d["min_W"]["W1"] == 0, d["min_W"]
EOF

# A gnuplot that exits 0 after writing a truncated PNG (a full disk does that) installs
# nothing: the old simulate.png stays, and the run says the plot failed.
rm -rf fakebin trunc && mkdir -p fakebin trunc
cat >fakebin/gnuplot <<'FAKE'
#!/bin/sh
# writes the PNG signature only, then reports success; started early (no arguments), it
# is fed "outfile = '...'" per script on its standard input (src/io/gnuplot_run.h)
if [ $# -eq 0 ]; then
    while read -r line; do
        case $line in "outfile = "*) f=$(printf '%s' "${line#outfile = }" | tr -d "'"); printf '\211PNG\r\n' >"$f" ;; esac
    done
    exit 0
fi
for a in "$@"; do
    case $a in outfile=*) f=${a#outfile=}; f=$(printf '%s' "$f" | tr -d "'") ;; esac
done
printf '\211PNG\r\n' >"$f"
exit 0
FAKE
chmod +x fakebin/gnuplot
echo old >trunc/simulate.png
PATH="$PWD/fakebin:$PATH" "$MLPV" simulate "$SRC/examples/moving_force.json" -o trunc -q 2>trunc.err
rc=$?
[ $rc -ne 0 ] || fail "a truncated PNG was accepted (exit 0)"
grep -q 'incomplete' trunc.err || fail "truncated PNG: message $(cat trunc.err)"
[ "$(cat trunc/simulate.png)" = old ] || fail "a truncated PNG replaced simulate.png"
ls -a trunc | grep -q '\.tmp\.' && fail "a temporary PNG was left: $(ls -a trunc)"

# Implausible input still runs, with a warning on stdout and in simulate.json: a vehicle
# that never reaches the span, a run that ends with a vehicle on it, km/h given as m/s,
# vehicles overlapping at t = 0. A plain crossing has none.
warn_case() { # NAME PATTERN SCENARIO --set...
    local name=$1 pattern=$2 scn=$3
    shift 3
    "$MLPV" simulate "$scn" -o "w_$name" "$@" >"w_$name.out" || { fail "$name: exit $?"; return; }
    grep -q "warning: .*$pattern" "w_$name.out" || fail "$name: no warning /$pattern/: $(cat "w_$name.out")"
    grep -q "\"warnings\":.*$pattern" <(tr -d '\n\t' <"w_$name/simulate.json") ||
        fail "$name: simulate.json has no warning /$pattern/"
}
warn_case never 'never reaches the span' "$SRC/examples/moving_force.json" \
    --set 'vehicles[0].position=-5' --set 'vehicles[0].speed=-20'
warn_case truncated 'still on the span at the end' "$SRC/examples/moving_force.json" --set simulate.duration=0.3
warn_case kmh 'above 150 m/s' "$SRC/examples/moving_force.json" --set 'vehicles[0].speed=200'
warn_case overlap 'overlap at t = 0' "$SRC/examples/half_car.json" --set 'platoon={"count": 2, "spacing": 1.0}'
"$MLPV" simulate "$SRC/examples/paper_hard.json" -o w_none >w_none.out || fail "paper_hard: exit $?"
grep -q warning w_none.out && fail "a plain crossing warns: $(grep warning w_none.out)"
grep -q '"warnings":[[:space:]]*\[\]' w_none/simulate.json || fail "paper_hard: warnings is not []"

# Legends name the vehicle and the axle of each contact (the CSV keeps W1..Wm).
"$MLPV" simulate "$SRC/examples/half_car.json" -o legends -q --set 'platoon={"count": 2, "spacing": 12.0}' ||
    fail "half-car platoon: exit $?"
grep -q "title 'W4: vehicle 2, rear axle'" legends/simulate.gp || fail "no vehicle/axle legend in simulate.gp"
grep -q "title 'W1: vehicle 1, front axle'" legends/positions.gp || fail "no vehicle/axle legend in positions.gp"

# "-" reads the scenario from standard input; the result equals the file's.
"$MLPV" simulate - -o stdin_run -q --set name=moving_force <"$SRC/examples/moving_force.json" ||
    fail "simulate -: exit $?"
"$MLPV" simulate "$SRC/examples/moving_force.json" -o file_run -q || fail "simulate file: exit $?"
cmp -s stdin_run/simulate.csv file_run/simulate.csv || fail "simulate - and the file differ"

# A one-row run (a duration below the output step) is a result: its plots are drawn, exit 0.
"$MLPV" simulate "$SRC/examples/moving_force.json" -o onerow -q --set simulate.duration=1e-6 ||
    fail "one-row run: exit $?"
[ "$(wc -l <onerow/simulate.csv)" -eq 2 ] || fail "one-row run: $(wc -l <onerow/simulate.csv) lines in simulate.csv"
if command -v gnuplot >/dev/null; then
    [ -s onerow/simulate.png ] && [ -s onerow/positions.png ] || fail "one-row run: no plots"
fi

# --set changes the run: three points become one, speed changes the duration.
out="$TMP/set"
"$MLPV" simulate "$SRC/examples/paper_soft.json" -o "$out" -q --set 'simulate.points=[10]' \
    --set simulate.output_step=0.02 --set vehicles[0].speed=20 || fail "--set run"
csv_check "$out" "t,w@10,W1,W2,W3,W4,W5" "$(rows 80/20+1 0.02)"

# Default folder out/<scenario name> relative to the working directory; an existing
# folder is reused, never wiped.
mkdir -p "$TMP/cwd/out/moving-force"
echo keep >"$TMP/cwd/out/moving-force/notes.txt"
(cd "$TMP/cwd" && "$MLPV" simulate "$SRC/examples/moving_force.json" --set simulate.output_step=0.01 >/dev/null) ||
    fail "simulate with the default output folder"
[ -s "$TMP/cwd/out/moving-force/simulate.csv" ] || fail "default folder out/moving-force not used"
[ "$(cat "$TMP/cwd/out/moving-force/notes.txt" 2>/dev/null)" = keep ] || fail "existing folder was wiped"
# parents are created
"$MLPV" simulate "$SRC/examples/moving_force.json" -o "$TMP/a/b/c" -q --set simulate.output_step=0.05 ||
    fail "nested -o"
[ -s "$TMP/a/b/c/simulate.json" ] || fail "nested -o folder not created"

# the .gp scripts rerun by hand in their folder
if [ $have_gnuplot = 1 ]; then
    (cd "$TMP/paper_soft" && rm -f simulate.png && gnuplot simulate.gp 2>&1) || fail "gnuplot simulate.gp by hand"
    [ -s "$TMP/paper_soft/simulate.png" ] || fail "gnuplot simulate.gp did not write simulate.png"
fi

# Without gnuplot the data and the scripts are still written, with a one-line note.
mkdir -p "$TMP/emptybin"
out="$TMP/plain"
PATH="$TMP/emptybin" "$MLPV" simulate "$SRC/examples/moving_force.json" -o "$out" \
    --set simulate.output_step=0.01 >"$TMP/nognuplot.stdout" 2>&1 || fail "simulate without gnuplot: $(cat "$TMP/nognuplot.stdout")"
grep -q 'gnuplot not found' "$TMP/nognuplot.stdout" || fail "no note when gnuplot is missing"
[ "$(grep -c gnuplot "$TMP/nognuplot.stdout")" -eq 1 ] || fail "the gnuplot note is not one line"
for f in simulate.csv simulate.json simulate.gp positions.gp; do
    [ -s "$out/$f" ] || fail "without gnuplot: $f missing"
done
[ -e "$out/simulate.png" ] && fail "without gnuplot: simulate.png exists"

# Railway outputs: the HSLM-A1 example with a 41-point grid and the EN 1991-2 additional
# damping. The envelope in simulate.json equals the per-point extremes of simulate.csv,
# max_abs_a_deck is its largest, the modes meet the cut-off (three modes of 5, 20, 45 Hz:
# max(30, 7.5, 45) = 45 Hz), the damping is 1 % + Delta zeta(20 m) = 1.2965 %; envelope.gp
# is written with 5 points or more and removed with fewer or with --no-plots.
out="$TMP/rail"
"$MLPV" simulate "$SRC/examples/train_hslm_a1.json" -o "$out" \
    --set 'simulate.points={"from": 0, "to": 20, "count": 41}' --set simulate.output_step=0.004 \
    --set bridge.additional_damping=en1991-2 >"$TMP/rail.stdout" 2>&1 || fail "rail: $(cat "$TMP/rail.stdout")"
grep -q 'peak deck acceleration' "$TMP/rail.stdout" || fail "rail: no deck acceleration line"
grep -q 'additional damping EN 1991-2 for a 20 m span' "$TMP/rail.stdout" || fail "rail: no additional damping line"
python3 - "$out" <<'EOF' || fail "rail: envelope against simulate.csv"
import csv, json, math, sys
d = json.load(open(sys.argv[1] + "/simulate.json"))
rows = list(csv.DictReader(open(sys.argv[1] + "/simulate.csv")))
env = d["envelope"]
assert len(env["x"]) == 41 and env["x"][0] == 0 and env["x"][-1] == 20, env["x"]
def close(a, b):
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b), 1e-12)
best = (-1, None, None)
for i, x in enumerate(env["x"]):
    lab = "%g" % x
    w = [float(r["w@" + lab]) for r in rows]
    a = [abs(float(r["a@" + lab])) for r in rows]
    assert close(env["max_w"][i], max(w)) and close(env["min_w"][i], min(w)), lab
    assert close(env["max_abs_a"][i], max(a)) and close(d["max_abs_a"]["a@" + lab], max(a)), lab
    assert close(d["max_w"]["w@" + lab], max(w)), lab
    k = max(range(len(a)), key=lambda k: a[k])
    if a[k] > best[0]:
        best = (a[k], x, float(rows[k]["t"]))
deck = d["max_abs_a_deck"]
assert close(deck["value"], best[0]) and deck["x"] == best[1] and close(deck["t"], best[2]), (deck, best)
m = d["modes"]
assert m["kept"] == 3 and m["enough"] is True, m
assert abs(m["code_cutoff"] - 45) < 1e-9 and abs(m["highest_frequency"] - 45) < 1e-9, m
assert abs(m["first_frequency"] - 5) < 1e-12, m
dz = (0.0187 * 20 - 0.00064 * 400) / (1 - 0.0441 * 20 - 0.0044 * 400 + 0.000255 * 8000) / 100
assert all(abs(z - (0.01 + dz)) < 1e-12 for z in m["damping_ratios"]), m
assert d["max_body_acceleration"] == {} and d["warnings"] == [], d["warnings"]
assert d["DAF"] > 1
EOF
if [ $have_gnuplot = 1 ]; then
    [ -s "$out/envelope.png" ] || fail "rail: envelope.png missing"
fi
[ -s "$out/envelope.gp" ] || fail "rail: envelope.gp missing"
"$MLPV" simulate "$SRC/examples/train_hslm_a1.json" -o "$out" -q --set simulate.output_step=0.004 ||
    fail "rail: three points"
[ -e "$out/envelope.gp" ] && fail "rail: envelope.gp left from the 41-point run with 3 points"
"$MLPV" simulate "$SRC/examples/train_hslm_a1.json" -o "$out" -q --set simulate.output_step=0.004 \
    --set 'simulate.points={"from": 0, "to": 20, "count": 5}' --set bridge.modes=2 \
    --set vehicles[0].representation=sprung_axles \
    --set 'vehicles[0].axle_model={"axle_mass": 2000, "suspension_stiffness": 2e6, "suspension_damping": 4e4, "tyre_stiffness": 1.5e9}' \
    --no-plots || fail "rail: sprung axles"
[ -e "$out/envelope.gp" ] && fail "rail: envelope.gp left with --no-plots"
python3 - "$out/simulate.json" <<'EOF' || fail "rail: sprung axles, two modes"
import json, sys
d = json.load(open(sys.argv[1]))
assert any("bridge modes: 2 kept" in w for w in d["warnings"]), d["warnings"]
assert d["modes"]["enough"] is False and d["modes"]["code_cutoff"] == 30, d["modes"]
b = d["max_body_acceleration"]["vehicle1"]
assert 0 < b < 20, b
assert d["max_body_acceleration_detail"]["vehicle1"]["state"].startswith("v_b")
EOF

# help and version
"$MLPV" --help | grep -q "simulate SCENARIO" || fail "mlpv --help"
"$MLPV" --help | grep -q "(coming)" && fail "mlpv --help: a command is still labelled (coming)"
"$MLPV" simulate --version | grep -q '^mlpv ' || fail "mlpv simulate --version (a common flag)"
"$MLPV" simulate --help | grep -q -- "--set PATH=VALUE" || fail "mlpv simulate --help"
"$MLPV" --version | grep -Eq '^mlpv [0-9]+\.[0-9]+' || fail "mlpv --version"

if [ $fails -ne 0 ]; then
    echo "$fails failure(s)"
    exit 1
fi
echo "all cli_simulate checks passed"
