#!/usr/bin/env bash
# The EN 1991-2 check as one run (docs/rail.md): `mlpv sweep` of a scenario with a rail
# section. A 15 m deck (8 Hz) under HSLM-A10, the same train given as an axle list (built
# here from EN 1991-2's geometry as docs/rail.md states it) and HSLM-A1, 370..410 km/h.
# Checked against what the test computes itself:
#   - the speeds of each train: the grid, and every step / 5 within a step of each
#     resonance v = 3.6 n0 D / i in the range (A10: i = 2, 388.8 km/h; A1: none);
#   - the resonance speeds in rail.json;
#   - the axle list gives A10's rows (relative 1e-12: the offsets are the same sums, perhaps
#     in another order, and the integrator's steps follow them to rounding);
#   - the governing case is the largest max_abs_a of rail.csv; margin = limit - value;
#   - one row against `mlpv simulate --set rail.train=... --set vehicles[0].speed=...` of the
#     same case (the same numbers bit for bit: a second path through the command);
#   - pass/fail flips with the limit; the plots are PNGs;
#   - bad rail sections: exit 2 naming the key, no file written.
# Usage: bash cli_rail.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish

# A10's axles from the geometry of EN 1991-2 Figure 6.12 (docs/rail.md, "HSLM-A trains")
axles=$(python3 -c '
N, D, d, P = 11, 27.0, 2.0, 210e3
pc = [0, 3, 14, 17]
off = list(pc)
c1 = 17 + 3.525 / 2
off += [17 + 3.525, 17 + 3.525 + d]
off += [x for j in range(1, N + 2) for x in (c1 + j * D - d / 2, c1 + j * D + d / 2)]
c2 = c1 + (N + 2) * D
off += [c2 - 3.525 / 2 - d, c2 - 3.525 / 2]
off += [c2 + 3.525 / 2 + x for x in pc]
assert len(off) == 2 * N + 14
print("[" + ", ".join("[%r, %r]" % (x, P) for x in off) + "]")')

cat >rail.json <<EOF
{
  "name": "rail-check",
  "bridge": { "model": "simply_supported", "length": 15.0, "mass_per_length": 2.0e4,
              "first_frequency": 8.0, "damping_ratio": 0.0135, "modes": 4 },
  "vehicles": [ { "model": "train", "hslm": "A1", "position": 0.0, "speed": 100 } ],
  "rail": {
    "trains": ["A10", { "name": "my A10", "axles": $axles, "coach_length": 27 }, "A1"],
    "speeds_kmh": { "from": 370, "to": 410, "step": 10 },
    "line_speed_kmh": 340
  }
}
EOF

if ! "$MLPV" sweep rail.json -o out >run.out 2>run.err; then
    fail "rail check: exit $?: $(head -c 400 run.err)"
fi
grep -q "deck_acceleration: FAILS" run.out || fail "stdout does not give the verdict: $(cat run.out)"
for f in rail.csv rail.json sweep.csv sweep.json; do
    [ -s "out/$f" ] || fail "out/$f missing"
done
if command -v gnuplot >/dev/null; then
    for f in rail.png rail_envelope.png; do
        head -c 8 "out/$f" 2>/dev/null | od -An -tx1 | grep -q "89 50 4e 47" || fail "out/$f is not a PNG"
    done
fi

# one case by simulate: the governing one
read -r gtrain gspeed < <(python3 -c '
import json; g = json.load(open("out/rail.json"))["governing"]; print(g["train"].replace(" ", "_"), repr(g["speed"]))')
gtrain=${gtrain//_/ }
"$MLPV" simulate rail.json --set "rail.train=$gtrain" --set "vehicles[0].speed=$gspeed" -o one \
    --no-plots -q 2>one.err || fail "simulate of the governing case: $(head -c 300 one.err)"

msg=$(python3 - <<'PY' 2>&1
import csv, json, math
rows = list(csv.DictReader(open("out/rail.csv")))
js = json.load(open("out/rail.json"))
bad = []
n0, frm, to, step = 8.0, 370.0, 410.0, 10.0
def speeds(D):
    v = [frm + step * i for i in range(int((to - frm) / step + 1e-9) + 1)]
    res = []
    i = 1
    while True:
        vr = 3.6 * n0 * D / i
        if vr < frm - step: break
        if vr <= to + step:
            if frm <= vr <= to: res.append((i, vr))
            v += [vr + j * step / 5 for j in range(-4, 5) if frm <= vr + j * step / 5 <= to]
        i += 1
    v.sort()
    out = []
    for x in v:
        if not out or x - out[-1] > 1e-6 * step: out.append(x)
    return out, res
expect = {"A10": speeds(27.0), "my A10": speeds(27.0), "A1": speeds(18.0)}
for name, (sp, res) in expect.items():
    got = [float(r["speed_kmh"]) for r in rows if r["train"] == name]
    if len(got) != len(sp) or any(abs(a - b) > 1e-9 for a, b in zip(got, sp)):
        bad.append("%s speeds %s, expected %s" % (name, got, sp))
    tr = [t for t in js["trains"] if t["name"] == name][0]
    gres = [(r["order"], r["speed_kmh"]) for r in tr["resonances"]]
    if len(gres) != len(res) or any(a[0] != b[0] or abs(a[1] - b[1]) > 1e-9 for a, b in zip(gres, res)):
        bad.append("%s resonances %s, expected %s" % (name, gres, res))
    if tr["cases"] != len(sp): bad.append("%s cases %s" % (name, tr["cases"]))
if expect["A10"][1] != [(2, 3.6 * 8 * 27 / 2)]: bad.append("A10's resonance is not 388.8 km/h")
for r in rows:
    if r["status"] != "ok": bad.append("row %s failed" % r)
    on_grid = abs((float(r["speed_kmh"]) - frm) / step - round((float(r["speed_kmh"]) - frm) / step)) < 1e-6
    if int(r["refined"]) != (not on_grid): bad.append("refined flag of %s" % r["speed_kmh"])
    if abs(float(r["speed"]) * 3.6 - float(r["speed_kmh"])) > 1e-9 * float(r["speed_kmh"]):
        bad.append("speed in m/s of %s" % r["speed_kmh"])
# the axle list is A10
a10 = [r for r in rows if r["train"] == "A10"]
mine = [r for r in rows if r["train"] == "my A10"]
for a, b in zip(a10, mine):
    for k in ("max_abs_a", "max_w", "DAF"):
        if abs(float(a[k]) - float(b[k])) > 1e-12 * abs(float(a[k])):
            bad.append("my A10 %s at %s km/h: %s vs A10 %s" % (k, a["speed_kmh"], b[k], a[k]))
# governing: the largest acceleration of all rows
best = max(rows, key=lambda r: float(r["max_abs_a"]))
g = js["governing"]
if float(best["max_abs_a"]) != g["value"] or float(best["speed_kmh"]) != g["speed_kmh"]:
    bad.append("governing %s, rail.csv's largest %s" % (g, best))
if not (380 <= g["speed_kmh"] <= 400): bad.append("governing speed %s is not near 388.8" % g["speed_kmh"])
lim = js["limits"][0]
if lim["quantity"] != "deck_acceleration" or lim["limit"] != 3.5: bad.append("limit %s" % lim)
if abs(lim["margin"] - (3.5 - g["value"])) > 1e-12 or lim["pass"] or js["pass"]:
    bad.append("margin/pass %s" % lim)
if not js["speeds_kmh"]["covers_1.2_line_speed"]: bad.append("410 >= 1.2 x 340 not seen")
if js["modes"]["code_cutoff"] != 72 or not js["modes"]["enough"]: bad.append("modes %s" % js["modes"])
env = js["envelope"]
if len(env["x"]) != 21 or env["x"][0] != 0 or env["x"][-1] != 15:
    bad.append("default points: %s" % env["x"])
if max(env["max_abs_a"]) != g["value"]: bad.append("envelope max %s" % max(env["max_abs_a"]))
# the same case by mlpv simulate
sim = json.load(open("one/simulate.json"))
if sim["max_abs_a_deck"]["value"] != g["value"]:
    bad.append("simulate gives %r, the check %r" % (sim["max_abs_a_deck"]["value"], g["value"]))
print("\n".join(bad))
PY
)
[ -n "$msg" ] && fail "$msg"

# a higher limit passes
"$MLPV" sweep rail.json -o pass -q --no-plots --set rail.limits.deck_acceleration=20 \
    --set 'rail.trains=["A10"]' 2>pass.err || fail "limit 20: exit $?: $(head -c 300 pass.err)"
python3 -c '
import json, sys; j = json.load(open("pass/rail.json"))
sys.exit(0 if j["pass"] and j["limits"][0]["pass"] and j["limits"][0]["limit"] == 20 else 1)' ||
    fail "limit 20 m/s^2 does not pass"
[ -e pass/rail.png ] && fail "--no-plots drew rail.png"

# bad rail sections: exit 2, the key named, nothing written
bad() {
    local what=$1 want=$2
    shift 2
    rm -rf badout
    "$MLPV" sweep rail.json -o badout -q "$@" >bad.out 2>bad.err
    local rc=$?
    [ $rc -eq 2 ] || fail "$what: exit $rc, expected 2"
    grep -q -- "$want" bad.err || fail "$what: message lacks '$want': $(cat bad.err)"
    [ -n "$(ls -A badout 2>/dev/null)" ] && fail "$what: files written: $(ls badout)"
}
bad "unknown train" "rail.trains\[0\]" --set 'rail.trains=["A11"]'
bad "unknown key" "rail.speed" --set 'rail.speed=3'
bad "name with a quote" "rail.trains\[0\].name" --set 'rail.trains=[{"name": "x\"y", "axles": [[0, 1e5]]}]'
bad "a built-in name for a list" "rail.trains\[0\].name" --set 'rail.trains=[{"name": "A3", "axles": [[0, 1e5]]}]'
bad "twice" "listed twice" --set 'rail.trains=["A1", "A1"]'
bad "speeds down" "rail.speeds_kmh.to" --set 'rail.speeds_kmh.to=100'
bad "no speeds" "rail.speeds_kmh" --set 'rail.speeds_kmh=null'
bad "not a train" "vehicles\[0\].model" --set 'vehicles[0].model=force' --set 'vehicles[0].mass=1e4'
bad "no such vehicle" "rail.vehicle" --set 'rail.vehicle=3'
bad "with a sweep" "sweep" --set 'sweep={"axes": [{"key": "bridge.damping_ratio", "values": [0.01]}]}'
bad "selected train unknown" "rail.train" --set 'rail.train=A7'
bad "bad axle" "rail.trains\[1\].axles" --set 'rail.trains[1].axles=[[1, 1e5]]'
bad "bad track" "rail.track" --set 'rail.track=slab'

finish
