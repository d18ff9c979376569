#!/usr/bin/env bash
# mlpv analyze: analyze.csv / eig.csv columns and rows (with and without a speed axis),
# analyze.json, plots and scripts, bit-identical results for any --threads, inf where a norm
# is unbounded, bad channels and flags rejected with exit 2, the paper example's defaults.
# Usage: bash cli_analyze.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
have_gnuplot=0
command -v gnuplot >/dev/null 2>&1 && have_gnuplot=1

# One sprung mass and one quarter car on a 4-mode bridge: 8 + 2 + 4 = 14 states.
cat >small.json <<'EOF'
{
  "name": "small",
  "bridge": { "model": "simply_supported", "length": 20.0, "mass_per_length": 1.0e4,
              "first_frequency": 2.0, "damping_ratio": 0.05, "modes": 4 },
  "vehicles": [
    { "model": "sprung_mass", "mass": 3.0e4, "frequency": 3.0, "damping_ratio": 0.1,
      "position": 0.0, "speed": 20.0 },
    { "model": "quarter_car", "body_mass": 4000, "axle_mass": 500, "suspension_stiffness": 3e5,
      "suspension_damping": 1.2e4, "tyre_stiffness": 2e6, "tyre_damping": 500,
      "position": -12.0, "speed": 20.0 }
  ],
  "analyze": { "grid": { "from": -2, "to": 40, "count": 22 }, "speeds": [15, 25, 35],
               "inputs": ["d", "road"], "outputs": ["w@10", "susp"] }
}
EOF
NX=14

# table_check FILE HEADER ROWS: exact header, ROWS data rows, every row as wide as the header.
table_check() {
    local f=$1 header=$2 rows=$3
    [ -f "$f" ] || { fail "$f missing"; return; }
    [ "$(head -n 1 "$f")" = "$header" ] || fail "$f header '$(head -n 1 "$f")', expected '$header'"
    local n=$(($(wc -l <"$f") - 1))
    [ "$n" -eq "$rows" ] || fail "$f has $n rows, expected $rows"
    awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$f" ||
        fail "$f: rows with a different number of fields than the header"
}

# --- position x speed grid, default threads ---
"$MLPV" analyze small.json -o out1 >out1.log 2>&1 || fail "analyze small.json: $(cat out1.log)"
# with a speed axis the summary says at which speed the worst point is
grep -Eq 'worst frozen spectral abscissa .* at position [-0-9.e+]+ m, speed [0-9.e+]+ m/s' out1.log ||
    fail "the worst point's speed is not printed: $(grep worst out1.log)"
table_check out1/analyze.csv "position,speed,time,abscissa,min_damping,h2,hinf,hinf_freq,lyap" 66
table_check out1/eig.csv "position,speed,re,im,branch" $((66 * NX))
# rows are position-major: the first three rows are position -2 at 15, 25, 35 m/s
[ "$(sed -n 2,4p out1/analyze.csv | cut -d, -f1,2 | tr '\n' ' ')" = "-2,15 -2,25 -2,35 " ] ||
    fail "analyze.csv row order: $(sed -n 2,4p out1/analyze.csv | cut -d, -f1,2 | tr '\n' ' ')"
# time = position / speed for vehicle 1 starting at 0 (position 40 at 25 m/s: 1.6 s)
awk -F, '$1 == 40 && $2 == 25 && ($3 < 1.6 - 1e-9 || $3 > 1.6 + 1e-9) { bad = 1 } END { exit bad }' \
    out1/analyze.csv || fail "analyze.csv time column"
# outputs w@10 and the strokes have no feedthrough from d or road (the tyre damping only reaches
# W): every point stable and certified, finite norms
awk -F, 'NR > 1 && ($4 >= 0 || $9 != 1 || $6 == "inf" || $7 == "inf") { bad = 1 } END { exit bad }' \
    out1/analyze.csv || fail "small.json: expected every point stable, certified, finite norms"
grep -q '"worst_abscissa"' out1/analyze.json || fail "analyze.json: no worst_abscissa"
grep -q '"max_hinf"' out1/analyze.json || fail "analyze.json: no max_hinf"
grep -q '"realization"' out1/analyze.json || fail "analyze.json: no realization note"
grep -q '"output_rows":.*"susp1", "susp2"' out1/analyze.json || fail "analyze.json: output rows"
grep -q 'worst frozen spectral abscissa' out1.log || fail "no report printed: $(cat out1.log)"
for plot in stability norms heatmap rootloci; do
    [ -f "out1/$plot.gp" ] || fail "out1/$plot.gp missing"
    if [ $have_gnuplot -eq 1 ]; then
        [ -s "out1/$plot.png" ] || fail "out1/$plot.png missing"
    fi
done
ls out1 | grep -q '\.tmp\.' && fail "temporary files left in out1"

# --- results independent of the thread count, bit for bit ---
for t in 1 3; do
    "$MLPV" analyze small.json -o "out_t$t" --threads $t -q || fail "--threads $t"
    cmp -s out1/analyze.csv "out_t$t/analyze.csv" || fail "analyze.csv differs with --threads $t"
    cmp -s out1/eig.csv "out_t$t/eig.csv" || fail "eig.csv differs with --threads $t"
done
quiet=$("$MLPV" analyze small.json -o out_q -q --threads 2 2>&1)
[ -z "$quiet" ] || fail "-q printed: $quiet"

# --- no speed axis; acceleration output: D != 0 while a vehicle is on the span -> h2 = inf ---
cat >nospeed.json <<'EOF'
{
  "name": "nospeed",
  "bridge": { "model": "simply_supported", "length": 20.0, "mass_per_length": 1.0e4,
              "first_frequency": 2.0, "damping_ratio": 0.05, "modes": 3 },
  "vehicles": [ { "model": "sprung_mass", "mass": 3.0e4, "frequency": 3.0, "damping_ratio": 0.1,
                  "position": 0.0, "speed": 20.0 } ],
  "analyze": { "grid": { "from": -5, "to": 25, "count": 7 }, "outputs": ["a@10"] }
}
EOF
"$MLPV" analyze nospeed.json -o out3 -q || fail "analyze nospeed.json"
table_check out3/analyze.csv "position,time,abscissa,min_damping,h2,hinf,hinf_freq,lyap" 7
table_check out3/eig.csv "position,re,im,branch" $((7 * 8))
# on the span (0 < x < 20) the force accelerates the bridge at once: h2 = inf, hinf finite
awk -F, 'NR > 1 && $1 > 0 && $1 < 20 && ($5 != "inf" || $6 == "inf") { bad = 1 }
         NR > 1 && ($1 < 0 || $1 > 20) && $5 == "inf" { bad = 1 } END { exit bad }' \
    out3/analyze.csv || fail "a@10: expected h2 = inf exactly on the span: $(cat out3/analyze.csv)"
[ -f out3/heatmap.gp ] && fail "heatmap.gp written without a speed axis"

# --- compute without eig: no eig.csv, no root loci ---
"$MLPV" analyze nospeed.json -o out4 -q --set 'analyze.compute=["hinf"]' || fail "compute hinf"
[ -f out4/eig.csv ] && fail "eig.csv written although compute lacks eig"
awk -F, 'NR > 1 && $5 != "nan" { bad = 1 } END { exit bad }' out4/analyze.csv ||
    fail "h2 not computed should be nan"
# no norm computed: no norms plot (it would show nothing), and none left from before
"$MLPV" analyze nospeed.json -o out5 -q || fail "analyze with norms"
"$MLPV" analyze nospeed.json -o out5 -q --set 'analyze.compute=["eig"]' || fail "compute eig"
[ -e out5/norms.png ] || [ -e out5/norms.gp ] && fail "norms plot without norms: $(ls out5)"
# the same folder, first with eig, then without: no stale eig.csv or root loci are left
"$MLPV" analyze nospeed.json -o out5 -q || fail "analyze with eig"
[ -f out5/eig.csv ] || fail "out5: no eig.csv with eig (the check below would prove nothing)"
"$MLPV" analyze nospeed.json -o out5 -q --set 'analyze.compute=["hinf"]' || fail "compute hinf again"
[ -e out5/eig.csv ] || [ -e out5/rootloci.png ] || [ -e out5/rootloci.gp ] &&
    fail "a stale eig.csv or root locus of the earlier run is left: $(ls out5)"

# --- bad usage and bad channels: exit 2, nothing written ---
check2() {
    local name=$1 pattern=$2
    shift 2
    "$@" >"$name.out" 2>&1
    local rc=$?
    [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2: $(cat "$name.out")"
    grep -Eq -- "$pattern" "$name.out" || fail "$name: message: $(cat "$name.out")"
}
check2 bad_output 'analyze.outputs\[0\].*outside the span' "$MLPV" analyze small.json -o bad1 \
    --set 'analyze.outputs=["w@99"]'
check2 bad_input 'analyze.inputs\[0\].*unknown input' "$MLPV" analyze small.json -o bad2 \
    --set 'analyze.inputs=["x"]'
check2 bad_contact 'analyze.inputs\[0\]' "$MLPV" analyze small.json -o bad3 --set 'analyze.inputs=["d3"]'
check2 bad_threads '--threads' "$MLPV" analyze small.json -o bad4 --threads 0
check2 bad_threads2 '--threads' "$MLPV" analyze small.json -o bad5 --threads two
check2 no_scenario 'missing the SCENARIO' "$MLPV" analyze
for d in bad1 bad2 bad3 bad4 bad5; do [ -e "$d" ] && fail "$d written on a bad run"; done
"$MLPV" analyze --help | grep -q 'analyze.csv' || fail "analyze --help"
"$MLPV" help analyze | grep -q -- '--threads' || fail "mlpv help analyze"

# --- the paper's hard platoon with the defaults: 201 positions, 30 states ---
"$MLPV" analyze "$SRC/examples/paper_hard.json" -o paper -q || fail "analyze paper_hard.json"
table_check paper/analyze.csv "position,time,abscissa,min_damping,h2,hinf,hinf_freq,lyap" 201
table_check paper/eig.csv "position,re,im,branch" $((201 * 30))
awk -F, 'NR > 1 && ($3 >= 0 || $8 != 1) { bad = 1 } END { exit bad }' paper/analyze.csv ||
    fail "paper_hard: expected frozen-stable and certified everywhere"

# --- analyze.stream: stream.csv with SPEC's columns, one row per speed ---
"$MLPV" analyze "$SRC/examples/stream_resonance.json" -o stream -q \
    --set 'analyze.speeds=[25,30]' --set analyze.grid.count=5 || fail "analyze stream_resonance.json"
head -1 stream/stream.csv | grep -q '^speed,period,max_multiplier,peak_w@' ||
    fail "stream.csv header: $(head -1 stream/stream.csv)"
[ "$(($(wc -l <stream/stream.csv) - 1))" -eq 2 ] || fail "stream.csv: expected 2 speeds"
awk -F, 'NR > 1 && ($3 <= 0 || $3 >= 1) { bad = 1 } END { exit bad }' stream/stream.csv ||
    fail "stream: multipliers should lie in (0, 1) for this stable stream"

# --- certificates: certificate.json with a verified pdlf for one hard vehicle, 3 modes ---
"$MLPV" analyze "$SRC/examples/paper_hard.json" -o cert -q --set platoon.count=1 \
    --set 'analyze.compute=["eig","pdlf"]' --set analyze.modes=3 --set analyze.grid.count=21 ||
    fail "analyze with pdlf"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["pdlf"]["status"] in ("certified","not_certified"), d["pdlf"]; print("pdlf", d["pdlf"]["status"])' \
    cert/certificate.json || fail "certificate.json"

# --- nonlinear elements: linearised at rest by default, or where analyze.linearize_at says ---
"$MLPV" analyze "$SRC/examples/truck_bilinear_damper_pothole.json" -o lin0 -q --set analyze.grid.count=5 ||
    fail "analyze truck (at rest)"
"$MLPV" analyze "$SRC/examples/truck_bilinear_damper_pothole.json" -o lin1 -q --set analyze.grid.count=5 \
    --set 'analyze.linearize_at=[{"element":"suspension","deflection":0.01,"rate":0.2}]' ||
    fail "analyze truck (linearize_at)"
grep -q '"linearization":.*"static_equilibrium"' lin0/analyze.json || fail "analyze.json: static_equilibrium"
grep -q '"linearization":.*"linearize_at"' lin1/analyze.json || fail "analyze.json: linearize_at"
cmp -s lin0/analyze.csv lin1/analyze.csv && fail "linearize_at did not change the frozen system"

finish
