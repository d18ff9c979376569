#!/usr/bin/env bash
# Bad scenarios and bad usage: exit status (2 usage/scenario, 1 work failed), the JSON
# path and line in the message, and no result file left behind.
# Usage: bash cli_errors.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
ncase=0

# A good scenario, one key a line, so that a case can break one line.
cat >good.json <<'EOF'
{
  "name": "good",
  "bridge": {
    "model": "simply_supported",
    "length": 20.0,
    "mass_per_length": 1.0e4,
    "first_frequency": 2.0,
    "damping_ratio": 0.05,
    "modes": 4
  },
  "vehicles": [
    { "model": "sprung_mass",
      "mass": 3.0e4,
      "frequency": 2.0,
      "damping_ratio": 0.1,
      "position": 0.0,
      "speed": 20.0 }
  ],
  "road": { "profile": "smooth" },
  "simulate": { "output_step": 0.01 }
}
EOF

# check NAME RC PATTERN OUTDIR -- COMMAND...: run, compare the exit status, grep -E the
# message for PATTERN, and require OUTDIR to be absent or empty afterwards.
check() {
    local name=$1 want=$2 pattern=$3 outdir=$4
    shift 5
    ncase=$((ncase + 1))
    "$@" >"$name.stdout" 2>"$name.stderr"
    local rc=$?
    if [ $rc -ne "$want" ]; then
        fail "$name: exit $rc, expected $want; stderr: $(cat "$name.stderr")"
        return
    fi
    if [ -z "$pattern" ]; then
        [ -s "$name.stderr" ] && fail "$name: unexpected message: $(cat "$name.stderr")"
    elif ! grep -Eq -- "$pattern" "$name.stderr"; then
        fail "$name: stderr does not match /$pattern/: $(cat "$name.stderr")"
        return
    fi
    if ! grep -q '^mlpv: ' "$name.stderr" && [ "$want" -ne 0 ]; then
        fail "$name: message does not start with 'mlpv: ': $(cat "$name.stderr")"
    fi
    if [ -n "$outdir" ] && [ -d "$outdir" ] && [ -n "$(ls -A "$outdir")" ]; then
        fail "$name: files left in $outdir: $(ls -A "$outdir" | tr '\n' ' ')"
    fi
    echo "ok: $name: $(head -n 1 "$name.stderr")"
}

# bad NAME PATTERN SED [FLAGS...]: good.json edited by SED must exit 2 with PATTERN.
bad() {
    local name=$1 pattern=$2 expr=$3
    shift 3
    sed -e "$expr" good.json >"$name.json"
    check "$name" 2 "$pattern" "out_$name" -- "$MLPV" simulate "$name.json" -o "out_$name" "$@"
}

# the good scenario really is good (else every case below proves nothing)
check good 0 '' "" -- "$MLPV" simulate good.json -o out_good -q
rm -rf out_good

# --- bad scenario files: exit 2, JSON path and line ---
bad syntax_missing_colon 'syntax error.*line 5' '5s/"length":/"length"/'
bad syntax_double_comma 'syntax error.*line [0-9]+' '5s/20.0,/20.0,,/'
bad unknown_key 'bridge\.mass_per_lenght.*line 6' '6s/mass_per_length/mass_per_lenght/'
bad wrong_type 'bridge\.length.*line 5' '5s/20.0/"20"/'
bad negative_mass 'mlpv: negative_mass\.json: vehicles\[0\]\.mass: must be > 0 \(got -3\), line 13' '13s/3.0e4/-3/'
bad overflow_1e400 'bridge\.mass_per_length.*line 6' '6s/1.0e4/1e400/'
bad zero_modes 'bridge\.modes.*line 9' '9s/4/0/'
bad road_class 'road\.class.*line 19' '19s/.*/  "road": { "profile": "iso8608", "class": "Z", "seed": 1 },/'
bad wrong_model_key 'vehicles\[0\]\.body_mass.*line 13' '13s/"mass"/"body_mass"/'
bad unknown_vehicle_model 'vehicles\[0\]\.model.*line 12' '12s/sprung_mass/tank/'
bad damping_ratio_range 'bridge\.damping_ratio.*line 8' '8s/0.05/1.5/'
bad ei_and_frequency 'bridge.*(EI|first_frequency)' '7s/$/ "EI": 2.6e9,/'
bad unterminated_comment 'line 20' '20s|$| /* never closed|'
bad duplicate_key 'length.*line 5' '5s/$/ "length": 30.0,/'
bad contact_law 'contact.*line 19' '19s/$/ "contact": "sticky",/'
bad negative_output_step 'simulate\.output_step.*line 20' '20s/0.01/-0.01/'
bad platoon_count 'platoon\.count.*line 18' '18s/$/ "platoon": { "count": 0, "spacing": 15 },/'
bad speed_string 'vehicles\[0\]\.speed.*line 17' '17s/20.0/"fast"/'
bad missing_length 'bridge\.length' '5d'
bad not_an_object '.' 's/.*//;1s/.*/[1, 2]/'
bad empty_file '.' 'd'
# --set on a good file
bad set_bad_value 'bridge\.length.*--set' '' --set bridge.length=-5
bad set_unknown_path '(vehicles|from --set|no such)' '' --set 'vehicles[3].mass=1'
bad set_unknown_key 'bogus.*--set' '' --set bogus=1
bad set_bad_json 'bridge\.modes' '' --set 'bridge.modes=[1,'

# --- bad usage: exit 2 ---
check set_no_equals 2 'PATH=VALUE' out_u1 -- "$MLPV" simulate good.json -o out_u1 --set nobody
check missing_file 2 'no_such\.json' out_u2 -- "$MLPV" simulate no_such.json -o out_u2
check bad_flag 2 "unknown flag '--frobnicate'" out_u3 -- "$MLPV" simulate good.json -o out_u3 --frobnicate
check missing_argument 2 'missing the SCENARIO' "" -- "$MLPV" simulate
check o_without_value 2 '-o needs a value' "" -- "$MLPV" simulate good.json -o
check set_without_value 2 '--set needs a value' out_u4 -- "$MLPV" simulate good.json -o out_u4 --set
check two_scenarios 2 'one scenario' out_u5 -- "$MLPV" simulate good.json good.json -o out_u5
check unknown_command 2 "unknown command 'frobnicate'" "" -- "$MLPV" frobnicate
check no_command 2 'usage' "" -- "$MLPV"
check demo_bad_print 2 'soft or hard' "" -- "$MLPV" demo --print-scenario medium
check demo_bad_flag 2 'unknown flag' out_u6 -- "$MLPV" demo -o out_u6 --fast
check directory_as_scenario 2 '.' out_u7 -- "$MLPV" simulate "$TMP" -o out_u7

# --- the work fails: exit 1 ---
echo file >not_a_dir
check output_under_a_file 2 'not a directory' "" -- "$MLPV" simulate good.json -o not_a_dir/sub -q
check step_budget 1 'CVODE steps by t = .*simulate.max_steps' "" -- "$MLPV" simulate good.json -o out_budget -q \
    --set bridge.mass_per_length=1e-20 --set simulate.max_steps=20000
# a moving force takes the exact modal solution (guide): on that deck its deflection
# overflows, said so (a 1e-308 kg/m deck at 2 Hz has EI ~ 1e-305 N m^2)
check modal_overflow 1 'non-finite' "" -- "$MLPV" simulate good.json -o out_overflow -q \
    --set bridge.mass_per_length=1e-308 \
    --set 'vehicles[0]={"model": "force", "mass": 1000, "position": 0, "speed": 20}'
check step_budget_bad 2 'simulate.max_steps' "" -- "$MLPV" simulate good.json -q --set simulate.max_steps=5
check analyze_bad_threads 2 '--threads' "" -- "$MLPV" analyze good.json --threads 0
check simulate_bad_threads 2 '--threads: expected an integer in 1..256' out_bt -- "$MLPV" simulate good.json -o out_bt --threads 257
check tune_no_section 2 'has no tune section' "" -- "$MLPV" tune good.json

# A write that fails half way (file size limit) leaves the previous good result intact
# and no temporary file behind: with plots (simulate_plot.bin fails), and without, at the
# first block of simulate.csv (8 kB) and after a few (300 kB of its 650 kB), its rows
# formatted on one thread and on three.
"$MLPV" simulate good.json -o keep -q || fail "simulate into keep/"
before=$(cat keep/simulate.csv keep/simulate.json | cksum)
for run in "8 2 --plots" "8 1 --no-plots" "8 3 --no-plots" "300 1 --no-plots" "300 3 --no-plots"; do
    read -r limit threads plots <<<"$run"
    extra=()
    [ "$plots" = --no-plots ] && extra=(--no-plots)
    ncase=$((ncase + 1))
    (
        trap '' XFSZ
        ulimit -f "$limit"
        exec "$MLPV" simulate good.json -o keep -q --set simulate.output_step=0.0005 --threads "$threads" "${extra[@]}"
    ) >write_fail.stdout 2>write_fail.stderr
    rc=$?
    w="write_fail ($run)"
    [ $rc -eq 1 ] || fail "$w: exit $rc, expected 1: $(cat write_fail.stderr)"
    grep -q 'cannot write' write_fail.stderr || fail "$w: message: $(cat write_fail.stderr)"
    # the reason is the system's, whichever thread wrote (not "Success": errno lost)
    grep -q 'File too large' write_fail.stderr || fail "$w: reason not given: $(cat write_fail.stderr)"
    [ "$(cat keep/simulate.csv keep/simulate.json | cksum)" = "$before" ] || fail "$w: previous result clobbered"
    if ls -A keep | grep -q '\.tmp\.\|\.mlpv-run'; then fail "$w: temporary file left: $(ls -A keep)"; fi
    echo "ok: $w: $(head -n 1 write_fail.stderr)"
done

# A bad scenario run into a folder with a good result leaves it alone.
check bad_into_good 2 'vehicles\[0\]\.mass' "" -- "$MLPV" simulate negative_mass.json -o keep
[ "$(cat keep/simulate.csv keep/simulate.json | cksum)" = "$before" ] || fail "bad_into_good: result changed"

echo "$ncase cases"
finish
