#!/usr/bin/env bash
# Every tune example round trips (hardening issue, item 9): `mlpv analyze` and
# `mlpv simulate` of the tuned.json that `mlpv tune` wrote give the numbers tune reported.
# A structural actuator is not a contact: the `road` and `d` inputs get one column per
# road contact, simulate.csv has W columns for the road contacts only, and the peak tyre
# force is a tyre's. The actuator's own force is a separate column and summary entry.
# Usage: bash cli_tune_roundtrip.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish

n=0
for ex in "$SRC"/examples/tune_*.json; do
    e=$(basename "$ex" .json)
    n=$((n + 1))
    # a short budget: the round trip holds for whatever point the tuning ends on
    "$MLPV" tune "$ex" -o "$e" -q --set tune.max_evals=30 >"$e.out" 2>"$e.err" ||
        { fail "$e: tune exit $? ($(cat "$e.err"))"; continue; }
    "$MLPV" analyze "$e/tuned.json" -o "$e/an" -q 2>"$e.an.err" ||
        fail "$e: analyze tuned.json exit $? ($(cat "$e.an.err"))"
    "$MLPV" simulate "$e/tuned.json" -o "$e/sim" -q 2>"$e.sim.err" ||
        fail "$e: simulate tuned.json exit $? ($(cat "$e.sim.err"))"
    python3 - "$e" <<'EOF' || fail "$e: the tuned scenario does not give the tune's numbers (above)"
import csv, json, sys
d = sys.argv[1]
tune = json.load(open(d + "/tune.json"))
ver = json.load(open(d + "/verify.json"))
an = json.load(open(d + "/an/analyze.json"))
sim = json.load(open(d + "/sim/simulate.json"))
tuned = json.load(open(d + "/tuned.json"))
head = next(csv.reader(open(d + "/sim/simulate.csv")))
W = [c for c in head if c[0] == "W" and c[1:].isdigit()]
act = [c for c in head if c.startswith("actuator")]
o = tune["objective"]
def close(a, b, rel, what):
    assert abs(a - b) <= rel * abs(b), "%s: %r against %r (rel %.1e > %.0e)" % (what, a, b, abs(a - b) / abs(b), rel)
    print("%s: %s %.10g = %.10g" % (d, what, a, b))
# the analysis runs the tune's grid and channels
assert an["grid"]["count"] == tune["grid"]["count"], (an["grid"], tune["grid"])
assert an["channels"]["inputs"] == o["inputs"] and an["channels"]["outputs"] == o["outputs"], an["channels"]
# one input column per road contact (an actuator adds none), as many as simulate.csv's W
per = len(an["channels"]["input_columns"]) // len(o["inputs"])
assert per == len(W), "%d input columns per channel, %d contacts (%s)" % (per, len(W), W)
assert set(sim["max_dynamic_force"]) == set(W), sim["max_dynamic_force"]
if "structure" in tuned["controller"]:
    assert act == ["actuator1"], head
    # the actuator's peak is the structural entry of verify.json, the last u column (same run)
    u = ver["peak_actuator_force"]
    last = u["u%d" % len(u)]
    close(sim["max_actuator_force"]["actuator1"], last, 1e-9, "actuator peak force")
else:
    assert not act and "max_actuator_force" not in sim, head
# frozen numbers: the same analysis code on the same grid; the H-infinity norms are each
# within the relative bisection tolerance hinf_tol (1e-7) of the peak, so two of them
# agree within 2e-7; eigenvalues to rounding (1e-9 relative)
# (a time-domain objective without an abscissa constraint computes no abscissa: "nan")
if tune["abscissa"]["tuned"] != "nan":
    close(an["worst_abscissa"]["value"], tune["abscissa"]["tuned"], 1e-9, "worst abscissa")
if o["type"] == "hinf_max":
    close(an["max_hinf"]["value"], o["tuned"], 2e-7, "max H-infinity norm")
elif o["type"] == "peak" and o["outputs"] == ["W"]:
    # the same crossing, integrated with the same options: the peak dynamic tyre force
    close(max(sim["max_dynamic_force"].values()), o["tuned"], 1e-9, "peak dynamic tyre force")
else:
    raise SystemExit("no round-trip check for objective %s %s" % (o["type"], o["outputs"]))
# the crossing's peaks as verify.json reported them for the tuned system
for k, v in ver["peak_w"].items():
    close(max(sim["max_w"][k], -sim["min_w"][k]), v["tuned"], 1e-9, "peak " + k)
EOF
done
[ "$n" -ge 4 ] || fail "only $n tune examples found"

finish "($n examples)"
