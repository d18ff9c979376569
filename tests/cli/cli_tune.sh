#!/usr/bin/env bash
# mlpv tune and mlpv export --schedule end to end: the output files and their keys, the
# tuned scenario running unchanged in simulate and analyze (and reproducing verify.json's
# tuned peak), the exported header compiled and evaluated, and the error cases.
# Usage: bash cli_tune.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish

# --- the platoon, shared passive suspension (a short budget: this checks the plumbing) ---
"$MLPV" tune "$SRC/examples/tune_platoon.json" -o P -q --set tune.max_evals=30 \
    --set tune.grid.count=9 >p.out 2>p.err || fail "tune platoon: exit $? ($(cat p.err))"
for f in tune.json tuned.json verify.csv verify.json verify.gp; do
    [ -s "P/$f" ] || fail "P/$f missing"
done
python3 - P <<'EOF' || fail "P/tune.json or verify.json: see above"
import json, sys
d = json.load(open(sys.argv[1] + "/tune.json"))
for k in ("parameters", "objective", "constraints", "algorithm", "evaluations", "nlopt_result"):
    assert k in d, "tune.json: missing " + k
assert set(d["parameters"]) == {"frequency", "damping_ratio"}, d["parameters"]
o = d["objective"]
# the start (the vehicles' own values) is evaluated first, so the best is never worse
assert o["tuned"] <= o["passive"] * (1 + 1e-12), o
assert d["evaluations"] <= 30, d["evaluations"]
v = json.load(open(sys.argv[1] + "/verify.json"))
assert "w@10" in v["peak_w"] and "W5" in v["peak_dynamic_force"], v.keys()
EOF
head -n 1 P/verify.csv | grep -q '^t,w@5:passive,w@5:tuned,w@10:passive,w@10:tuned,w@15:passive,w@15:tuned,W1:passive,W1:tuned' ||
    fail "P/verify.csv header: $(head -n 1 P/verify.csv)"
# tuned.json runs unchanged; its simulated peak is verify.json's tuned peak (same plant,
# same options: the same numbers to the printed digits, 1e-9 relative)
"$MLPV" simulate P/tuned.json -o PS -q || fail "simulate tuned.json: exit $?"
"$MLPV" analyze P/tuned.json -o PA -q --set analyze.grid.count=5 || fail "analyze tuned.json: exit $?"
python3 - P PS <<'EOF' || fail "tuned.json does not reproduce verify.json"
import json, sys
v = json.load(open(sys.argv[1] + "/verify.json"))["peak_w"]["w@10"]["tuned"]
s = json.load(open(sys.argv[2] + "/simulate.json"))["max_w"]
s = s["w@10"] if isinstance(s, dict) else s[1]
assert abs(v - s) <= 1e-9 * abs(v), (v, s)
EOF

# --- a half car (front and rear damping) and a bilinear damper's bump and rebound rates:
# the tuned.json of each reproduces verify.json's tuned peak (1e-9 relative, as above) ---
"$MLPV" tune "$SRC/examples/tune_half_car.json" -o H -q --set tune.max_evals=20 \
    >h.out 2>h.err || fail "tune half car: exit $? ($(cat h.err))"
"$MLPV" tune "$SRC/examples/tune_bilinear_damper.json" -o B -q --set tune.max_evals=12 \
    --set bridge.modes=8 >b.out 2>b.err || fail "tune bilinear damper: exit $? ($(cat b.err))"
"$MLPV" simulate H/tuned.json -o HS -q || fail "simulate H/tuned.json: exit $?"
"$MLPV" simulate B/tuned.json -o BS -q || fail "simulate B/tuned.json: exit $?"
python3 - H HS B BS <<'EOF' || fail "half car / bilinear tuning: see above"
import json, sys
want = {"H": {"front.suspension_damping", "rear.suspension_damping"},
        "B": {"suspension_damping.bump", "suspension_damping.rebound"}}
for d, s in ((sys.argv[1], sys.argv[2]), (sys.argv[3], sys.argv[4])):
    t = json.load(open(d + "/tune.json"))
    assert set(t["parameters"]) == want[d], t["parameters"]
    assert t["objective"]["tuned"] <= t["objective"]["passive"] * (1 + 1e-12), t["objective"]
    c = json.load(open(d + "/tuned.json"))["controller"]
    assert set(c["parameters"]) == want[d], c
    v = json.load(open(d + "/verify.json"))["peak_w"]["w@10"]["tuned"]
    m = json.load(open(s + "/simulate.json"))["max_w"]
    m = m["w@10"] if isinstance(m, dict) else m[1]
    assert abs(v - m) <= 1e-9 * abs(v), (d, v, m)
EOF

# --- scheduled skyhook + velocity feedback under constraints ---
"$MLPV" tune "$SRC/examples/tune_skyhook_schedule.json" -o S -q --set tune.max_evals=40 \
    >s.out 2>s.err || fail "tune skyhook: exit $? ($(cat s.err))"
python3 - S <<'EOF' || fail "S/tune.json: see above"
import json, sys
d = json.load(open(sys.argv[1] + "/tune.json"))
sc = d["schedule"]
assert sc["knots"] == [0, 10, 20] and sc["names"] == ["c_sky", "gain"], sc
assert len(sc["values"]) == 3 and all(len(r) == 2 for r in sc["values"])
c = d["constraints"]
assert d["feasible"] is True
assert c["abscissa_max"]["tuned"] <= c["abscissa_max"]["limit"], c
assert c["force_max"]["tuned"] <= c["force_max"]["limit"], c
EOF
head -n 1 S/verify.csv | grep -q ',u1:tuned,u2:tuned$' || fail "S/verify.csv: no actuator columns"
for e in csv json h; do
    "$MLPV" export S/tune.json --schedule "X/schedule.$e" -q || fail "export .$e: exit $?"
done
"$MLPV" export S/tuned.json --schedule X/from_tuned.csv -q || fail "export from tuned.json"
# a destabilising gain: the summary counts the infinite norms instead of printing "max inf"
"$MLPV" analyze S/tuned.json -o U --set controller.parameters.gain=-3e5 >U.log 2>&1 ||
    fail "analyze of a destabilised tuned.json: $(cat U.log)"
grep -q 'H-infinity norm infinite at [0-9]* of [0-9]* points' U.log || fail "unstable summary: $(cat U.log)"
grep -q 'max H-infinity norm inf' U.log && fail "the summary prints an infinite max norm"
cmp -s X/schedule.csv X/from_tuned.csv || fail "tune.json and tuned.json give different schedules"
if command -v cc >/dev/null 2>&1; then
    cat >eval.c <<'EOF'
#include "X/schedule.h"
#include <stdio.h>
int main(void)
{
    double g[TUNE_SKYHOOK_SCHEDULE_NGAINS], x[] = {-5, 0, 5, 10, 20, 30};
    for (int i = 0; i < 6; i++) {
        tune_skyhook_schedule_eval(x[i], g);
        printf("%.17g %.17g\n", g[0], g[1]);
    }
    return 0;
}
EOF
    if cc -std=c11 -Wall -Wextra -Werror -o eval eval.c 2>cc.err; then
        ./eval >eval.out
        python3 - S eval.out <<'EOF' || fail "the exported header does not interpolate the knots"
import json, sys
v = json.load(open(sys.argv[1] + "/tune.json"))["schedule"]["values"]
got = [list(map(float, l.split())) for l in open(sys.argv[2])]
want = [v[0], v[0], [(a + b) / 2 for a, b in zip(v[0], v[1])], v[1], v[2], v[2]]
for g, w in zip(got, want):
    for a, b in zip(g, w):
        assert abs(a - b) <= 1e-12 * max(1, abs(b)), (got, want)
EOF
    else
        fail "the exported header does not compile: $(cat cc.err)"
    fi
else
    echo "note: no cc, the exported header is not compiled"
fi

# the demo's embedded copy of examples/tune_platoon.json is the file, byte for byte
python3 - "$MLPV" "$SRC/examples/tune_platoon.json" <<'EOF' || fail "the demo's tuned platoon differs from examples/tune_platoon.json"
import sys
assert open(sys.argv[2], "rb").read() in open(sys.argv[1], "rb").read()
EOF

# --- errors ---
check() {
    local name=$1 want=$2 pattern=$3
    shift 3
    "$@" >"$name.out" 2>"$name.err"
    local rc=$?
    [ $rc -eq "$want" ] || { fail "$name: exit $rc, expected $want ($(cat "$name.err"))"; return; }
    grep -Eq -- "$pattern" "$name.err" || fail "$name: message '$(cat "$name.err")' lacks '$pattern'"
}
T="$SRC/examples/tune_platoon.json"
check bad_law 2 'tune.suspension.law: must be one of passive' "$MLPV" tune "$T" -q --set tune.suspension.law=sky
check bad_gain 2 'tune.suspension.bounds.*has no gain "c_gnd"' "$MLPV" tune "$T" -q \
    --set 'tune.suspension.bounds={"c_gnd":[0,1]}'
check bad_bounds 2 'tune.suspension.bounds.frequency.*lo <= hi' "$MLPV" tune "$T" -q \
    --set 'tune.suspension.bounds.frequency=[3,1]'
check bad_algorithm 2 'unknown NLopt algorithm' "$MLPV" tune "$T" -q --set tune.algorithm=LN_NOPE
check bad_gradient 2 'tune.gradient: must be one of analytic, finite_differences' "$MLPV" tune "$T" -q --set tune.gradient=fd
check bad_law_bound 2 'tune.suspension.bounds.suspension_damping.rebound.*its lower bound.*rebound must be >= 0' \
    "$MLPV" tune "$SRC/examples/tune_bilinear_damper.json" -q \
    --set 'tune.suspension.bounds={"suspension_damping.bump":[2e3,4e4],"suspension_damping.rebound":[-1,5]}'
check bad_ratio_bound 2 'tune.suspension.bounds.damping_ratio.*upper bound.*damping_ratio must be in' \
    "$MLPV" tune "$T" -q --set 'tune.suspension.bounds.damping_ratio=[0.1,1.5]'
check no_plain_damping 2 'has no gain "suspension_damping"' "$MLPV" tune "$SRC/examples/tune_bilinear_damper.json" -q \
    --set 'tune.suspension.bounds={"suspension_damping":[1,2]}'
check bad_channel 2 'tune.objective' "$MLPV" tune "$T" -q --set 'tune.objective.outputs=["w@99"]'
check retune 2 'already tuned' "$MLPV" tune P/tuned.json -q --set 'tune={}'
check bad_param 2 'controller.parameters.freq' "$MLPV" simulate P/tuned.json -q \
    --set controller.parameters.freq=2
check export_ext 2 'must end in .csv, .json or .h' "$MLPV" export S/tune.json --schedule x.txt
check export_lpv_tune 2 'is a tuning result \(tune.json\), not a scenario' "$MLPV" export S/tune.json --lpv x.json
check export_bad 2 'neither a tune.json' "$MLPV" export "$T" --schedule x.csv
check export_usage 2 'missing --schedule' "$MLPV" export S/tune.json

# the closed loop's certificate when analyze.compute asks for one
if "$MLPV" tune "$SRC/examples/tune_skyhook_schedule.json" -o C -q --set tune.max_evals=20 \
    --set 'analyze.compute=["eig","pdlf"]' --set analyze.modes=3 --set analyze.grid.count=11; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["pdlf"]["status"] in ("certified", "not_certified")' \
        C/certificate.json || { echo "FAIL: closed-loop certificate.json"; fails=$((fails + 1)); }
else
    echo "FAIL: tune with a closed-loop certificate"; fails=$((fails + 1))
fi

finish
