#!/usr/bin/env bash
# mlpv tune from a frozen-unstable start (hardening issue, item 10). One sprung mass of
# tune_platoon.json at 60 m/s is frozen-unstable with its own suspension (15 Hz): the
# moving mass's frozen abscissa is +0.086 1/s, so every frozen H-infinity norm is infinite
# and ordered nothing (tune used to print "passive inf, tuned inf", exit 0 and write the
# start as tuned.json). Now the tuning first minimises the worst abscissa, then the norm:
#  - a stabilisable case ends stable, with a finite norm that analyze of tuned.json
#    reproduces on a stable grid;
#  - with bounds that hold no stable point (15..20 Hz at 100 m/s) it says so, exits 1 and
#    writes nothing (an earlier run's files stay);
#  - the summary lists every tuned parameter and flags those that ended on a bound;
#  - the dynamic structure law and velocity_feedback share a sign: D = gain > 0 damps.
# Usage: bash cli_tune_unstable.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
EX="$SRC/examples/tune_platoon.json"
ONE=(--set platoon.count=1 --set tune.max_evals=60)

# --- the start is frozen-unstable: analyze of the untuned scenario on the tune's grid ---
"$MLPV" analyze "$EX" -o start -q "${ONE[@]}" --set vehicles[0].speed=60 \
    --set 'analyze={"grid": {"from": 0, "to": 80, "count": 33}, "compute": ["eig"]}' ||
    fail "analyze start: exit $?"
python3 -c 'import json,sys; a=json.load(open("start/analyze.json")); print("start: unstable at %d of 33 points, worst abscissa %.4g 1/s" % (a["counts"]["unstable"], a["worst_abscissa"]["value"])); sys.exit(a["counts"]["unstable"] == 0)' ||
    fail "the start should be frozen-unstable (the test's premise)"

# --- stabilisable: stable, finite, reproduced by analyze of tuned.json ---
"$MLPV" tune "$EX" -o T "${ONE[@]}" --set vehicles[0].speed=60 >t.out 2>t.err ||
    fail "tune (stabilisable): exit $? ($(cat t.err))"
grep -q "frozen-unstable start: stabilised first" t.out || fail "the summary does not say the start was unstable: $(cat t.out)"
grep -q "inf (nan" t.out && fail "the summary prints a nan percentage: $(cat t.out)"
"$MLPV" analyze T/tuned.json -o T/an -q || fail "analyze tuned.json: exit $?"
python3 - <<'EOF' || fail "stabilised tuning (above)"
import json, math
t = json.load(open("T/tune.json"))
a = json.load(open("T/an/analyze.json"))
assert t["start_unstable"] is True and t["stable"] is True, (t["start_unstable"], t["stable"])
o = t["objective"]
assert o["passive"] == "inf" and isinstance(o["tuned"], float) and math.isfinite(o["tuned"]), o
# independent of tune's own verdict: the analysis of the tuned scenario, every point stable
assert a["counts"]["unstable"] == 0 and a["worst_abscissa"]["value"] < 0, a["counts"]
# the same norm: each within the bisection tolerance hinf_tol = 1e-7 of the peak
assert abs(a["max_hinf"]["value"] - o["tuned"]) <= 2e-7 * o["tuned"], (a["max_hinf"], o)
print("stabilised: %s, abscissa %.4g 1/s, max hinf %.6g" % (t["parameters"], a["worst_abscissa"]["value"], o["tuned"]))
EOF

# --- no stable point in the bounds: exit 1, nothing written, old files kept ---
mkdir -p U && echo old >U/tuned.json && echo old >U/tune.json
"$MLPV" tune "$EX" -o U "${ONE[@]}" --set vehicles[0].speed=100 \
    --set 'tune.suspension.bounds.frequency=[15, 20]' >u.out 2>u.err
rc=$?
[ "$rc" -eq 1 ] || fail "no stabilising point: exit $rc, expected 1 ($(cat u.err))"
grep -q "no stabilising point found" u.err || fail "no clear message: $(cat u.err)"
grep -q "abscissa of" u.err || fail "the message does not give the least unstable abscissa: $(cat u.err)"
[ "$(cat U/tuned.json)" = old ] && [ "$(cat U/tune.json)" = old ] || fail "U: an earlier run's files were replaced"
[ "$(ls U)" = "$(printf 'tune.json\ntuned.json')" ] || fail "U: files written: $(ls U)"
ls -A U | grep -q '\.tmp' && fail "U: temporary files left"

# --- every parameter listed, those on a bound flagged (stdout and tune.json) ---
"$MLPV" tune "$EX" -o B --set tune.max_evals=20 --set tune.grid.count=9 \
    --set 'tune.suspension.bounds.damping_ratio=[0.05, 0.1]' >b.out 2>b.err || fail "tune B: exit $?"
python3 - <<'EOF' || fail "bound flags (above)"
import json, re
t = json.load(open("B/tune.json"))
out = open("b.out").read()
lo, hi = 0.05, 0.1
for name, v in t["parameters"].items():
    line = [l for l in out.splitlines() if re.match(r"\s+%s\s" % re.escape(name), l)]
    assert len(line) == 1, "%s: not listed once in %r" % (name, out)
    b = t["bounds"][name]
    where = "lower" if v <= b[0] + 1e-9 * (b[1] - b[0]) else "upper" if v >= b[1] - 1e-9 * (b[1] - b[0]) else None
    assert t["at_bound"].get(name) == where, (name, v, b, t["at_bound"])
    assert ("(at its %s bound)" % where in line[0]) if where else "bound" not in line[0], line[0]
# a damping ratio capped at 0.1 (the start 0.1 is already the top): it must end there
assert t["at_bound"].get("damping_ratio") == "upper", t["at_bound"]
print("flags:", t["at_bound"])
EOF

# --- one sign: dynamic D = g (B = C = 0) is velocity_feedback gain = g, and it damps ---
SKY="$SRC/examples/tune_skyhook_schedule.json"
run() { # $1 folder, $2 structure section: every bound a point, so the law is evaluated as given
    "$MLPV" tune "$SKY" -o "$1" -q --set "tune={\"structure\": $2, \"objective\": {\"type\": \"hinf_max\", \"inputs\": [\"road\"], \"outputs\": [\"w@10\"]}, \"grid\": {\"from\": 0, \"to\": 20, \"count\": 11}}" ||
        fail "$1: tune exit $?"
}
run VF '{"law": "velocity_feedback", "sensor": 10, "bounds": {"gain": [2e5, 2e5]}}'
run DY '{"law": "dynamic", "sensor": 10, "order": 1, "bounds": {"A": [-50, -50], "B": [0, 0], "C": [0, 0], "D": [2e5, 2e5]}}'
python3 - <<'EOF' || fail "sign convention (above)"
import json
vf, dy = json.load(open("VF/tune.json")), json.load(open("DY/tune.json"))
# the same closed loop apart from a decoupled controller pole at -50 1/s: equal norms and
# abscissae to rounding; both below the uncontrolled bridge's -zeta omega = -0.2513 1/s
for k in ("objective", "abscissa"):
    a, b = vf[k]["tuned"], dy[k]["tuned"]
    assert abs(a - b) <= 1e-9 * abs(a), (k, a, b)
assert vf["abscissa"]["tuned"] < vf["abscissa"]["passive"] - 0.1, vf["abscissa"]
assert vf["objective"]["tuned"] < vf["objective"]["passive"], vf["objective"]
print("D = gain = 2e5: abscissa %.6g (passive %.6g), hinf %.6g (passive %.6g)" % (
    dy["abscissa"]["tuned"], dy["abscissa"]["passive"], dy["objective"]["tuned"], dy["objective"]["passive"]))
EOF

finish
