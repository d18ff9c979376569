#!/usr/bin/env bash
# mlpv synthesize SCENARIO end to end on examples/synthesize_paper_hard.json (the seed
# paper's bridge and hard vehicle, midspan actuator and velocity sensor, 4 of 10 modes,
# 3 positions): the files, their key numbers against each other (synthesize.json's
# "comparison" is verify.json's numbers: the tuned law, its gap to gamma, the three peaks),
# the suspension channels (fsusp.1, susp.1) at one position, and bad sections exit 2
# naming the key without writing anything.
# Usage: bash cli_synthesize_scenario.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
EX="$SRC/examples/synthesize_paper_hard.json"

"$MLPV" synthesize "$EX" -o S >s.out 2>s.err || fail "synthesize: exit $? ($(cat s.err))"
for f in synthesize.json controller.json verify.csv verify.json verify.gp; do
    [ -s "S/$f" ] || fail "S/$f missing"
done
grep -q "full-order plant, frozen: stable" s.out || fail "summary: $(cat s.out)"
python3 - S <<'PY' || fail "S/*.json: see above"
import json, sys, csv
d = sys.argv[1]
s = json.load(open(d + "/synthesize.json"))
v = json.load(open(d + "/verify.json"))
c = json.load(open(d + "/controller.json"))
g = v["gamma"]
# the same synthesis in both files; gamma is the back-off's (1.02 gamma_opt at most)
assert abs(s["gamma"] - g) <= 1e-12 * g, (s["gamma"], g)
assert v["gamma_opt"] <= g <= 1.02 * v["gamma_opt"] * (1 + 1e-9), v
# verified on all 10 modes: stable, and the frozen norm of the full loop below gamma is not
# promised (unmodelled modes), but it must be finite
assert v["full_order_frozen"]["stable"] is True and v["full_order_frozen"]["hinf_max"] > 0, v
p = v["peaks"]["w@10"]
assert p["lpv"] < p["open"], p      # the controller lowers the peak of the crossing
assert p["tuned"] <= p["open"] * (1 + 1e-9), p
# verify.csv's columns are the peaks of verify.json
rows = list(csv.DictReader(open(d + "/verify.csv")))
for k, run in (("w@10:open", "open"), ("w@10:lpv", "lpv"), ("w@10:tuned", "tuned")):
    m = max(abs(float(r[k])) for r in rows)
    assert abs(m - p[run]) <= 1e-9 * p[run], (k, m, p[run])
assert "u1:lpv" in rows[0] and "u:tuned" in rows[0], rows[0].keys()
# synthesize.json reports the comparison: the same numbers as verify.json
cmp = s["comparison"]
assert cmp == v, "synthesize.json comparison != verify.json"
t = cmp["tuned"]
assert t["law"] == "velocity_feedback" and t["parameter"] == "gain", t
assert t["bounds"][0] <= t["gain"] <= t["bounds"][1] and t["evaluations"] > 0, t
assert t["algorithm"].startswith("GN_DIRECT_L"), t
assert abs(t["gap_to_gamma"] - (t["frozen_hinf_max"] - g)) <= 1e-12 * g, t
assert t["frozen_hinf_max"] <= t["open_loop_hinf_max"] * (1 + 1e-12), t  # 0 is the start point
PY

# the suspension channels at one position (an LTI problem): the full-order optimum is below
# the tuned stroke gain's norm (1e-5: the SDP's margins), the comparison is tune's k_e
"$MLPV" synthesize "$EX" -o U -q --set 'synthesize.actuators=["fsusp.1"]' --set 'synthesize.measurements=["susp.1"]' \
    --set 'synthesize.grid={"from": 10, "to": 10, "count": 1}' --set 'synthesize.compare_bounds=[-1e8, 1e8]' \
    >u.out 2>u.err || fail "suspension synthesize: exit $? ($(cat u.err))"
python3 - U <<'PY' || fail "U/synthesize.json: see above"
import json, sys
s = json.load(open(sys.argv[1] + "/synthesize.json"))
t = s["comparison"]["tuned"]
assert s["status"] == "certified", s["status"]
assert t["law"] == "state_feedback" and t["parameter"] == "k_e", t
assert s["gamma_opt"] <= t["frozen_hinf_max"] * (1 + 1e-5), (s["gamma_opt"], t)
assert s["partition"] and "fsusp.1" in json.dumps(s), "the actuator is not named"
u = s["comparison"]["peak_control_force"]["u1:lpv"]
assert u == u and u >= 0, u  # finite: the force of the controller inside the vehicle
PY

# bad sections: exit 2, the key named, no folder written
bad() { # name, expected text, --set ...
    local name=$1 want=$2
    shift 2
    "$MLPV" synthesize "$EX" -o "B_$name" -q "$@" >b.out 2>b.err
    local rc=$?
    [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2 ($(cat b.err))"
    grep -q -- "$want" b.err || fail "$name: message does not name $want: $(cat b.err)"
    [ ! -e "B_$name/synthesize.json" ] || fail "$name: wrote a result"
}
bad unknown_key "synthesize.gains" --set synthesize.gains=1
bad actuator "synthesize.actuators\[0\]" --set 'synthesize.actuators=["f@30"]'
bad actuator_name "synthesize.actuators\[0\]" --set 'synthesize.actuators=["u@10"]'
bad measurement "synthesize.measurements\[0\]" --set 'synthesize.measurements=["a@10"]'
bad performance "synthesize.performance\[0\]" --set 'synthesize.performance=["W"]'
bad method "synthesize.method" --set synthesize.method=hinf
bad weight "synthesize.performance\[0\].weight" --set 'synthesize.performance=[{"output": "w@10", "weight": -1}]'
bad grid "synthesize.grid.count" --set synthesize.grid.count=0
bad rate "synthesize.rate" --set 'synthesize.rate=[0, 10]'
bad susp_vehicle "synthesize.actuators\[0\]" --set 'synthesize.actuators=["fsusp.3"]' \
    --set 'synthesize.measurements=["susp.1"]'
bad susp_measurement_vehicle "synthesize.measurements\[0\]" --set 'synthesize.actuators=["fsusp.1"]' \
    --set 'synthesize.measurements=["susp.2"]'
bad susp_no_suspension "synthesize.actuators\[0\]" --set 'vehicles[0]={"model": "force", "mass": 3e4, "position": 0, "speed": 30}' \
    --set 'synthesize.actuators=["fsusp.1"]' --set 'synthesize.measurements=["susp.1"]'
bad susp_mixed "synthesize.measurements" --set 'synthesize.actuators=["fsusp.1"]'
bad susp_not_alone "synthesize.actuators" --set 'synthesize.actuators=["fsusp.1", "f@10"]' \
    --set 'synthesize.measurements=["susp.1"]'
bad compare_bounds "synthesize.compare_bounds" --set 'synthesize.compare_bounds=[1, 0]'
bad ybasis_constant_x "synthesize.ybasis" --set 'synthesize.ybasis="pwl"'
bad ybasis_knot_on_point "synthesize.ybasis" --set 'synthesize.basis="pwl"' --set synthesize.knots=3 --set 'synthesize.ybasis="pwl"'
"$MLPV" synthesize "$EX" -o F -q --method sf >f.out 2>f.err
[ $? -eq 2 ] && grep -q "synthesize.method" f.err || fail "--method on a scenario: $(cat f.err)"
"$MLPV" synthesize "$SRC/examples/paper_hard.json" -o N -q >n.out 2>n.err
[ $? -eq 2 ] && grep -q "synthesize section" n.err || fail "no section: $(cat n.err)"

finish
