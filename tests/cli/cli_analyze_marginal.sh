#!/usr/bin/env bash
# Marginal stability has one verdict (hardening issue, item 11). An undamped bridge keeps
# modes exactly on the imaginary axis where the vehicle cannot damp them: off the span,
# at the supports, and where a mode has a node under the contact (modes 4 and 8 at 5 m,
# the even modes at midspan). Rounding puts their abscissa at 0, -7e-15 or +1e-13
# depending on the speed, so "abscissa < 0" called some of these points stable and others
# not. The verdict now uses a tolerance relative to the spectrum's scale: stable where
# abscissa < -1e-8 max|lambda| (analyze.h MLPV_STABILITY_RTOL), marginal within it.
# Usage: bash cli_analyze_marginal.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
EX="$SRC/examples/tune_platoon.json" # its sprung mass, alone (platoon count 1)
AN='analyze={"grid": {"from": -5, "to": 25, "count": 7}, "speeds": [5, 10, 15, 20], "compute": ["eig", "h2", "hinf"]}'

"$MLPV" analyze "$EX" -o U --set bridge.damping_ratio=0 --set platoon.count=1 --set "$AN" >u.out ||
    fail "undamped: exit $?"
grep -q "marginal" u.out || fail "the summary does not count the marginal points: $(cat u.out)"
"$MLPV" analyze "$EX" -o D --set bridge.damping_ratio=0.005 --set platoon.count=1 --set "$AN" >d.out ||
    fail "damped: exit $?"
python3 - <<'EOF' || fail "verdicts (above)"
import csv, json, math
def rows(d):
    out = {}
    for r in csv.DictReader(open(d + "/analyze.csv")):
        out.setdefault(float(r["position"]), []).append(r)
    return out
u, d = rows("U"), rows("D")
ju, jd = json.load(open("U/analyze.json")), json.load(open("D/analyze.json"))
tol = ju["counts"]["stability_rtol"]
assert tol == 1e-8, tol
# positions where an undamped mode is decoupled from the vehicle at every speed
marginal = [-5.0, 0.0, 5.0, 10.0, 20.0, 25.0]
for x in marginal:
    ab = [float(r["abscissa"]) for r in u[x]]
    print("undamped, x = %g m: abscissa at 5..20 m/s %s" % (x, " ".join("%.2g" % a for a in ab)))
    # rounding only: far below 1e-8 x the fastest eigenvalue (~1.3e3 rad/s here)
    assert all(abs(a) < 1e-10 for a in ab), ab
    for r in u[x]: # not stable at any speed, so no finite norm either
        assert r["hinf"] == "inf" and r["h2"] == "inf", r
c = ju["counts"]
assert c["stable"] == 0, c
assert c["marginal"] == len(marginal) * 4, c
# the rest (15 m) is unstable for real (the moving mass's frozen term, +0.05 1/s at 5 m/s)
assert all(float(r["abscissa"]) > 1e-3 for r in u[15.0]), [r["abscissa"] for r in u[15.0]]
# a damped bridge off the span: -zeta omega_1 = -0.005 * 2 pi * 2 Hz at every speed, stable
for x in (-5.0, 25.0):
    for r in d[x]:
        assert abs(float(r["abscissa"]) + 0.005 * 2 * math.pi * 2) < 1e-9, r
        assert r["hinf"] != "inf", r
print("counts undamped", c, "damped", jd["counts"])
EOF

finish
