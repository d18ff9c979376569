#!/usr/bin/env bash
# mlpv synthesize LPVFILE (SPEC "Full-order LPV synthesis"):
#  - the one-point plant of tests/synth/test_lpvsyn_of.c (tests/cli/data/lpv_small_plant.json):
#    output feedback certified with gamma_opt within [-1e-6, +1e-4] of the DGKF optimum
#    1.3162202 found by bisection in that test (the SDP's eps and CSDP's tolerance sit above
#    it), gamma = 1.02 gamma_opt (the back-off) to 1e-12; the library's own numbers, 1.3162205
#    and 1.3425449, to their 8 printed digits (test_lpvctrl.c compares to 1e-9 with the
#    library call itself); state feedback within [-1e-8, +5e-7] of test_lpvsyn_sf.c's Riccati
#    iteration 0.97146918, never above output feedback; controller.json read back by mlpv
#    analyze, its frozen eigenvalues those the controller's A has (python: numpy when there);
#  - the 5-point rate-dependent plant of test_lpvsyn_of.c: controller.json has A_rate;
#  - the small plant without back-off: certified at gamma_opt;
#  - an unstable mode that no control reaches: infeasible, exit 1, synthesize.json with
#    status not_certified and gamma null, no controller file (an earlier one removed);
#  - LPVTools' Grid_Synthesis (examples/lpv_grid_synthesis.json): gamma_opt within [-1 %,
#    +1e-4] of the published 0.9250 / 1.02 (docs/synthesis.md), certified at 1.02 gamma_opt,
#    at most 0.9250 (1 + 1e-3). About 6 s of CPU (15 s wall on the loaded 2-core machine;
#    7 s CPU, 19 s wall under ASan, CSDP not instrumented): skipped under the sanitizers;
#  - bad input: no partition, D22 != 0, a partition that does not add up, non-finite
#    entries, unknown flags, a scenario: exit 2, a message naming what and where, no output.
# Usage: bash cli_synthesize.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
PY=$(command -v python3 || true)

SMALL=$SRC/tests/cli/data/lpv_small_plant.json
"$MLPV" synthesize "$SMALL" -o of >of.out 2>&1 || fail "small plant: exit $? ($(cat of.out))"
for f in synthesize.json controller.json controller.mat controller.h; do
    [ -s of/$f ] || fail "small plant: no $f"
done
"$MLPV" synthesize "$SMALL" --method sf -o sf -q || fail "small plant, state feedback: exit $?"
"$MLPV" analyze of/controller.json -o ctl -q || fail "mlpv analyze controller.json: exit $?"
"$MLPV" analyze of/controller.mat -o ctlm -q || fail "mlpv analyze controller.mat: exit $?"
cmp -s ctl/eig.csv ctlm/eig.csv || fail "controller.json and controller.mat analyse differently"
if [ -n "$PY" ]; then
    "$PY" - of/synthesize.json sf/synthesize.json of/controller.json ctl/eig.csv <<'PYEOF' || fail "small plant numbers"
import csv, json, sys
of, sf, ctl = (json.load(open(p)) for p in sys.argv[1:4])
g, gopt = of["gamma"], of["gamma_opt"]
print("small plant: gamma_opt %.10g, gamma %.10g, state feedback %.10g" % (gopt, g, sf["gamma"]))
assert of["status"] == "certified" and of["method"] == "output_feedback"
assert 1.3162202 * (1 - 1e-6) <= gopt <= 1.3162202 * (1 + 1e-4), gopt
assert abs(g / (1.02 * gopt) - 1) < 1e-12, (g, gopt)
assert abs(gopt - 1.3162205) <= 5e-8 and abs(g - 1.3425449) <= 5e-8, (gopt, g)
assert sf["status"] == "certified" and sf["method"] == "state_feedback"
# the SDP's eps (1e-7) and size weight lift it above the Riccati optimum, never below
assert 0.97146918 * (1 - 1e-8) <= sf["gamma"] <= 0.97146918 * (1 + 5e-7) and sf["gamma"] <= gopt, sf["gamma"]
v = of["verification"]
assert v["check"] < -v["min_margin"] and v["max_abscissa"] < 0 and v["max_cond_i_minus_yx"] >= 1
assert of["partition"] == {"disturbances": 2, "controls": 1, "performance": 2, "measurements": 1}
assert of["sdp"]["csdp_code"] == 0 and of["controller"]["states"] == 2
assert ctl["format"] == "mlpv-lpv" and ctl["format_version"] == 2
assert ctl["inputs"] == ["y"] and ctl["outputs"] == ["u"] and "A_rate" not in ctl
assert len(ctl["A"]) == 1 and len(ctl["A"][0]) == 2 and len(ctl["D"][0]) == 1
try:
    import numpy
    eig = sorted(numpy.linalg.eigvals(numpy.array(ctl["A"][0])), key=lambda z: (z.real, z.imag))
    back = sorted(complex(float(r["re"]), float(r["im"])) for r in csv.DictReader(open(sys.argv[4])))
    back.sort(key=lambda z: (z.real, z.imag))
    for a, b in zip(eig, back):  # eig.csv has 10 digits
        assert abs(a - b) <= 1e-9 * abs(a), (a, b)
    print("controller's frozen eigenvalues read back by mlpv analyze:", back)
except ImportError:
    pass
PYEOF
fi

# the 5-point rate-dependent plant (test_lpvsyn_of.c): A21 = -(1 + rho), X and Y on [1, rho]
{
    printf '{"format": "mlpv-lpv", "format_version": 2,\n'
    printf ' "parameters": [{"name": "rho", "values": [0, 0.25, 0.5, 0.75, 1], "rate": [-0.5, 0.5]}],\n'
    printf ' "basis": {"names": ["1", "rho"], "values": [[1, 0], [1, 0.25], [1, 0.5], [1, 0.75], [1, 1]],\n'
    printf '   "gradients": [[[0, 1]], [[0, 1]], [[0, 1]], [[0, 1]], [[0, 1]]]},\n'
    printf ' "A": [[[0, 1], [-1, -0.2]], [[0, 1], [-1.25, -0.2]], [[0, 1], [-1.5, -0.2]], [[0, 1], [-1.75, -0.2]], [[0, 1], [-2, -0.2]]],\n'
    for m in B C D; do
        case $m in
        B) one='[[0, 0, 0], [1, 0, 1]]' ;;
        C) one='[[1, 0], [0, 0], [1, 0]]' ;;
        D) one='[[0, 0, 0], [0, 0, 1], [0, 1, 0]]' ;;
        esac
        printf ' "%s": [%s, %s, %s, %s, %s],\n' $m "$one" "$one" "$one" "$one" "$one"
    done
    printf ' "partition": {"disturbances": 2, "controls": 1, "performance": 2, "measurements": 1}}\n'
} >rate5.json
"$MLPV" synthesize rate5.json -o r5 -q || fail "5-point rate-dependent plant: exit $?"
if [ -n "$PY" ]; then
    "$PY" - r5/synthesize.json r5/controller.json <<'PYEOF' || fail "5-point plant"
import json, sys
s, c = (json.load(open(p)) for p in sys.argv[1:3])
print("5 points, |rho'| <= 0.5, basis [1, rho]: gamma_opt %.8g, gamma %.8g" % (s["gamma_opt"], s["gamma"]))
assert s["status"] == "certified" and s["controller"]["rate_dependent"] is True
assert abs(s["gamma_opt"] - 1.6149302) <= 5e-7, s["gamma_opt"]  # test_lpvsyn_of.c's 8 digits
assert s["basis"] == {"x": "file", "functions": 2, "names": ["1", "rho"], "y": "file", "functions_y": 2}
assert c["parameters"][0]["rate"] == [-0.5, 0.5]
assert len(c["A_rate"]) == 5 and len(c["A_rate"][0]) == 1 and len(c["A_rate"][0][0]) == 2
PYEOF
fi
"$MLPV" synthesize rate5.json --ybasis constant -o r5c -q || fail "--ybasis constant: exit $?"
grep -q '"rate_dependent":[[:space:]]*false' r5c/synthesize.json || fail "--ybasis constant: rate-dependent controller"
grep -q A_rate r5c/controller.json && fail "--ybasis constant: A_rate written"

# no back-off: the controller at gamma_opt itself, reconstructed with N = U S^1/2 from the
# SVD of I - YX, passes our check (-6.7e-8): certified at gamma_opt
"$MLPV" synthesize "$SMALL" --backoff 0 -o b0 -q || fail "--backoff 0: exit $?"
grep -q '"status":[[:space:]]*"certified"' b0/synthesize.json || fail "--backoff 0: status"

# an unstable mode that no control reaches: the LMIs are infeasible, exit 1, synthesize.json
# says not_certified with gamma null, the stale controller of an earlier run is removed
{
    printf '{"format": "mlpv-lpv", "format_version": 2, "parameters": [{"name": "rho", "values": [0.5]}],\n'
    printf ' "A": [[[1, 0], [0, -1]]], "B": [[[1, 0], [0, 1]]], "C": [[[1, 0], [0, 0], [0, 1]]],\n'
    printf ' "D": [[[0, 0], [0, 1], [0, 0]]],\n'
    printf ' "partition": {"disturbances": 1, "controls": 1, "performance": 2, "measurements": 1}}\n'
} >unstabilizable.json
mkdir -p un && printf 'stale' >un/controller.h
"$MLPV" synthesize unstabilizable.json -o un >un.out 2>un.err
rc=$?
[ $rc -eq 1 ] || fail "unstabilizable: exit $rc (1 expected: not certified)"
grep -q 'no certified controller' un.err || fail "unstabilizable: stderr does not say so: $(cat un.err)"
grep -q 'NOT certified' un.out || fail "unstabilizable: stdout does not say so: $(cat un.out)"
grep -q '"status":[[:space:]]*"not_certified"' un/synthesize.json || fail "unstabilizable: status"
grep -q '"gamma":[[:space:]]*null' un/synthesize.json || fail "unstabilizable: gamma not null"
[ -e un/controller.h ] && fail "unstabilizable: a controller file is left"

# LPVTools' Grid_Synthesis: certified at 1.02 gamma_opt, at most the published 0.9250 (to
# 1e-3: LMI Lab stops above the optimum); too slow under ASan
if ldd "$MLPV" 2>/dev/null | grep -q -E 'libasan|libubsan'; then
    echo "Grid_Synthesis skipped under the sanitizers (6 s of CPU plain)"
else
    "$MLPV" synthesize "$SRC/examples/lpv_grid_synthesis.json" -o gs >gs.out 2>gs.err
    rc=$?
    [ $rc -eq 0 ] || fail "Grid_Synthesis: exit $rc (0 expected: certified): $(cat gs.err)"
    [ -e gs/controller.json ] || fail "Grid_Synthesis: no controller.json"
    if [ -n "$PY" ]; then
        "$PY" - gs/synthesize.json <<'PYEOF' || fail "Grid_Synthesis numbers"
import json, sys
d = json.load(open(sys.argv[1]))
pub = 0.9250 / 1.02  # LPVTools' first-stage minimum (BackOffFactor 1.02)
print("Grid_Synthesis: gamma_opt %.6g (published 0.9250 = 1.02 x %.6g), gamma %.6g, %s" % (d["gamma_opt"], pub, d["gamma"], d["status"]))
assert pub * (1 - 1e-2) <= d["gamma_opt"] <= pub * (1 + 1e-4), d["gamma_opt"]
assert d["status"] == "certified" and d["gamma"] <= 0.9250 * (1 + 1e-3), d["gamma"]
assert abs(d["gamma"] / (1.02 * d["gamma_opt"]) - 1) < 1e-12
assert d["basis"]["names"] == ["1", "cos p", "sin p"] and d["parameters"][0]["rate"] == [-5, 5]
assert d["sdp"]["variables"] > 0 and d["verification"]["check"] < 0
PYEOF
    fi
fi

# bad input: exit 2, the file and what is wrong named, nothing written
edit() { "$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); exec(sys.argv[2]); json.dump(d, open(sys.argv[3], "w"))' "$@"; }
if [ -n "$PY" ]; then
    edit "$SMALL" 'del d["partition"]' no_partition.json
    edit "$SMALL" 'd["D"][0][2][2] = 0.5' d22.json
    edit "$SMALL" 'd["partition"]["controls"] = 2' partition_sum.json
    edit "$SMALL" 'd["B"][0][1][0] = None' null_entry.json
    sed 's/\[-1.5, -0.2\]/[-1.5, 1e400]/' "$SMALL" >inf_entry.json
    check_bad() { # FILE PATTERN [FLAGS]
        local f=$1 pat=$2
        shift 2
        out=$("$MLPV" synthesize "$f" -o out_$f "$@" 2>&1)
        rc=$?
        [ $rc -eq 2 ] || fail "$f: exit $rc (want 2): $out"
        echo "$out" | grep -q -- "$pat" || fail "$f: message does not say '$pat': $out"
        [ ! -e "out_$f" ] || fail "$f: output folder created"
    }
    check_bad no_partition.json 'no_partition.json: no "partition"'
    check_bad d22.json 'D22 (measurement 1, control 1) is not zero at point 1 (rho = 0.5)'
    check_bad partition_sum.json 'partition (disturbances 2, controls 2, performance 2, measurements 1) does not add up'
    check_bad null_entry.json 'B at point 1 (rho = 0.5), entry (2, 1) is not a finite number'
    check_bad inf_entry.json 'A at point 1 (rho = 0.5), entry (2, 2) is not a finite number'
    check_bad no_partition.json "unknown flag '--bogus'" --bogus
    check_bad no_partition.json "--method 'xx'" --method xx
fi
cp of/controller.mat ctl_plant.mat # a format 2 .mat without a partition
out=$("$MLPV" synthesize ctl_plant.mat -o out_mat 2>&1)
[ $? -eq 2 ] && echo "$out" | grep -q 'ctl_plant.mat: no "partition"' || fail ".mat without partition: $out"
[ ! -e out_mat ] || fail ".mat without partition: output folder created"
for flags in "--backoff -1" "--backoff nan" "--knots 1.5 --basis pwl" "--knots 3" "--basis file" "--method sf --backoff 0.1"; do
    # shellcheck disable=SC2086
    out=$("$MLPV" synthesize "$SMALL" -o out_flags $flags 2>&1)
    [ $? -eq 2 ] || fail "synthesize $flags: not refused: $out"
    [ ! -e out_flags ] || fail "synthesize $flags: output folder created"
done
out=$("$MLPV" synthesize "$SRC/examples/paper_hard.json" -o out_scn 2>&1)
[ $? -eq 2 ] && echo "$out" | grep -q 'no synthesize section' || fail "scenario source: $out"
out=$("$MLPV" synthesize missing.json -o out_missing 2>&1)
[ $? -eq 2 ] && echo "$out" | grep -q 'cannot read missing.json' || fail "missing file: $out"
"$MLPV" synthesize --help | grep -q 'controller.h' || fail "--help does not list controller.h"

finish
