#!/usr/bin/env bash
# mlpv sweep plots: sweep.png (and sweep.gp, sweep.dat) for one axis, two axes in product
# (with sweep_map.png over both), Monte Carlo alone (histograms) and with axes, the analyze
# task, a text axis and failed cases; complete PNGs; the kept scripts rerun by hand; no map
# for one axis (and none left from an earlier run); simulate.plots = false and a missing
# gnuplot draw nothing.
# Usage: bash cli_sweep_plot.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
command -v gnuplot >/dev/null || { echo "gnuplot is missing (make installs gnuplot-nox)"; exit 1; }

# A complete PNG: the signature first, an IEND chunk last.
png_ok() {
    [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] &&
        [ "$(tail -c 12 "$1" | od -An -tx1 | tr -d ' \n')" = 0000000049454e44ae426082 ]
}

# sweep NAME SWEEP_SECTION [FLAGS...]: a 3-mode quarter car crossing a bump (fast), swept.
sweep() {
    local name=$1 section=$2
    shift 2
    cat >"$name.json" <<JSON
{ "name": "$name",
  "bridge": { "model": "simply_supported", "length": 20.0, "mass_per_length": 1.0e4,
              "first_frequency": 2.0, "damping_ratio": 0.02, "modes": 3 },
  "vehicles": [ { "model": "quarter_car", "body_mass": 4000, "axle_mass": 500,
      "suspension_stiffness": 3.0e5, "suspension_damping": 1.0e4,
      "tyre_stiffness": 2.0e6, "position": -5.0, "speed": 20.0 } ],
  "road": { "profile": "bump", "at": 4.0, "length": 1.0, "height": 0.02 },
  "simulate": { "points": [5.0, 10.0], "output_step": 0.01 },
  "analyze": { "grid": { "from": 0, "to": 20, "count": 5 } },
  "sweep": $section }
JSON
    "$MLPV" sweep "$name.json" -o "out_$name" --threads 2 -q "$@"
}

# drawn DIR PNG...: each PNG complete, each script reruns by hand into a complete PNG.
drawn() {
    local dir=$1 p
    shift
    for p in "$@"; do
        [ -f "$dir/$p.gp" ] || { fail "$dir: $p.gp missing"; continue; }
        png_ok "$dir/$p.png" || fail "$dir: $p.png missing or incomplete"
        rm -f "$dir/$p.png"
        (cd "$dir" && gnuplot "$p.gp" >/dev/null 2>&1) || fail "$dir: gnuplot $p.gp by hand"
        png_ok "$dir/$p.png" || fail "$dir: gnuplot $p.gp did not draw $p.png"
    done
    if ls -A "$dir" | grep -q '\.tmp\.'; then fail "$dir: temporary files left behind"; fi
}

SPEED='{ "key": "vehicles[0].speed", "from": 5, "to": 40, "count": 8 }'
MASS='{ "key": "vehicles[0].body_mass", "values": [2000, 4000, 6000] }'

# One axis: the metrics against it, no map.
sweep one "{ \"axes\": [ $SPEED ] }" || fail "one axis: exit $?"
drawn out_one sweep
[ -f out_one/sweep.dat ] || fail "one axis: sweep.dat missing"
[ "$(grep -vc '^#' out_one/sweep.dat)" -eq 8 ] || fail "one axis: sweep.dat has not 8 rows"
ls out_one | grep -q sweep_map && fail "one axis: a map was written"

# Two axes in product: a line per mass, and the map of DAF (one cell per case).
sweep two "{ \"axes\": [ $SPEED, $MASS ] }" || fail "two axes: exit $?"
drawn out_two sweep sweep_map
[ "$(grep -vc '^#' out_two/sweep_map.dat)" -eq 24 ] || fail "two axes: sweep_map.dat has not 24 cells"
grep -q "title 'vehicles\[0\].body_mass'" out_two/sweep.gp || fail "two axes: no legend titled by the key"
# an earlier map in the same folder goes when the sweep has none
"$MLPV" sweep one.json -o out_two -q || fail "one axis into out_two: exit $?"
ls out_two | grep -q sweep_map && fail "a stale sweep_map.* was left from the two-axis run"

# Many values of the second axis (coloured by value, log spaced), a third axis held at its
# first value.
sweep many '{ "axes": [ { "key": "vehicles[0].speed", "from": 5, "to": 40, "count": 6 },
  { "key": "vehicles[0].suspension_damping", "from": 1e3, "to": 1e5, "count": 12, "spacing": "log" },
  { "key": "bridge.damping_ratio", "values": [0.01, 0.05] } ] }' || fail "many: exit $?"
drawn out_many sweep sweep_map
grep -q 'lc palette' out_many/sweep.gp || fail "many: the 12 curves are not coloured by value"
grep -q 'set logscale y' out_many/sweep_map.gp || fail "many: the log axis is not on a log scale"
grep -q "at bridge.damping_ratio = 0.01" out_many/sweep.gp || fail "many: the third axis is not named"

# Monte Carlo alone: a histogram of each metric.
sweep mc '{ "monte_carlo": { "count": 40, "seed": 3, "vary": [
  { "key": "vehicles[0].body_mass", "uniform": [2000, 8000] } ] } }' || fail "mc: exit $?"
drawn out_mc sweep
grep -q 'smooth frequency' out_mc/sweep.gp || fail "mc: no histogram"
# ... and with two axes: the draws and their mean per mass
sweep mc2 "{ \"axes\": [ $SPEED, $MASS ], \"monte_carlo\": { \"count\": 5, \"seed\": 3, \"vary\": [
  { \"key\": \"road.height\", \"normal\": [0.02, 0.005] } ] } }" || fail "mc2: exit $?"
drawn out_mc2 sweep sweep_map
grep -q 'smooth unique' out_mc2/sweep.gp || fail "mc2: no mean of the draws"

# The analyze task over two axes: the map of the worst abscissa, white at 0.
sweep an '{ "task": "analyze", "axes": [ { "key": "vehicles[0].speed", "values": [10, 30] },
  { "key": "vehicles[0].suspension_damping", "values": [100, 1e4] } ] }' || fail "analyze: exit $?"
drawn out_an sweep sweep_map
grep -q "0 '#f7f7f7'" out_an/sweep_map.gp || fail "analyze: the map's palette is not white at 0"

# A text axis: its values as tic labels (quotes and commas in them do not shift columns).
sweep text '{ "axes": [ { "key": "name", "values": ["plain", "with, comma", "q\"uote"] },
  { "key": "vehicles[0].speed", "values": [10, 20] } ] }' || fail "text: exit $?"
drawn out_text sweep
ls out_text | grep -q sweep_map && fail "text: a map of a text axis"
grep -q "'q\"uote' 2" out_text/sweep.gp || fail "text: the tic labels are not the values"
# sweep.dat: case, x, colour, second-axis index, drawn, then every metric; sweep.csv's
# header has case, the 2 values, the metrics, status and message: as many fields
want=$(head -n 1 out_text/sweep.csv | awk -F, '{ print NF }')
[ "$(awk -F, '!/^#/ { print NF }' out_text/sweep.dat | sort -u)" = "$want" ] ||
    fail "text: sweep.dat rows are not all $want fields"

# Failed cases: the sweep exits 1 and the plots are drawn with the gaps.
sweep failed "{ \"axes\": [ $SPEED, { \"key\": \"simulate.max_steps\", \"values\": [1000, 100000] } ] }" \
    --set simulate.duration=20 --set simulate.output_step=0.001 2>/dev/null
[ $? -eq 1 ] || fail "failed cases: exit status not 1"
drawn out_failed sweep sweep_map
grep -q 'grey: no case computed' out_failed/sweep_map.gp || fail "failed: no grey for the failed cells"

# simulate.plots = false: no plot at all; no gnuplot: the scripts and a one-line note.
sweep noplot "{ \"axes\": [ $SPEED ] }" --set simulate.plots=false || fail "noplot: exit $?"
ls out_noplot | grep -q '\.gp$\|\.png$' && fail "simulate.plots = false: plots written"
mkdir -p emptybin
PATH="$TMP/emptybin" "$MLPV" sweep two.json -o nognuplot >nognuplot.out 2>&1 ||
    fail "sweep without gnuplot: $(cat nognuplot.out)"
[ "$(grep -c 'gnuplot not found' nognuplot.out)" -eq 1 ] || fail "no one-line note without gnuplot"
for f in sweep.gp sweep.dat sweep_map.gp sweep_map.dat; do
    [ -s nognuplot/$f ] || fail "without gnuplot: $f missing"
done
ls nognuplot | grep -q '\.png$' && fail "without gnuplot: a PNG exists"

finish
