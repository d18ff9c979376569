#!/usr/bin/env bash
# The three sweep examples (examples/sweep_*.json, quoted in docs/sweep.md) run and still
# give the numbers their comments quote, each made small with --set on its own sweep
# section (the whole files run in 2-7 s of CPU each; here a few cases): exit 0, the
# columns, the values of each case, the documented Monte Carlo draws, the same rows for
# any --threads, sweep.json's statistics.
# Usage: bash cli_sweep_examples.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish

# run NAME OUT [ARGS...]: mlpv sweep examples/NAME.json -o OUT -q ARGS, exit 0, no journal
run() {
    local name=$1 out=$2
    shift 2
    if ! "$MLPV" sweep "$SRC/examples/$name.json" -o "$out" -q "$@" >"$out.stdout" 2>"$out.stderr"; then
        fail "$name ($out): exit $?: $(head -c 400 "$out.stderr")"
        return 1
    fi
    [ -s "$out.stdout" ] && fail "$name: -q printed: $(head -c 200 "$out.stdout")"
    [ -e "$out/sweep.journal" ] && fail "$name: the journal was left behind"
    return 0
}

# check OUT PYTHON: run PYTHON with rows (sweep.csv as dicts, numbers as floats where they
# parse) and js (sweep.json); it prints nothing when all is well
check() {
    local out=$1 code=$2 msg
    msg=$(python3 - "$out" "$code" 2>&1 <<'PY'
import csv, json, sys
out, code = sys.argv[1], sys.argv[2]
def num(x):
    try: return float(x)
    except ValueError: return x
rows = [{k: num(v) for k, v in r.items()} for r in csv.DictReader(open(out + "/sweep.csv"))]
js = json.load(open(out + "/sweep.json"))
errors = []
def want(cond, what):
    if not cond: errors.append(what)
try:
    exec(code)
except Exception as e:
    errors.append("%s: %s" % (type(e).__name__, e))
print("; ".join(errors))
PY
) || msg="python3 failed: $msg"
    [ -z "$msg" ] || { fail "$out: $msg"; return 1; }
}

# sweep_speed: the platoon around its resonance, 26..30 m/s; 30 m/s is paper_hard.json
run sweep_speed speed --set 'sweep.axes[0].from=26' --set 'sweep.axes[0].to=30' \
    --set 'sweep.axes[0].count=5' &&
    check speed '
want([r["vehicles[0].speed"] for r in rows] == [26, 27, 28, 29, 30], "speeds %s" % [r["vehicles[0].speed"] for r in rows])
want(all(r["status"] == "ok" for r in rows), "a case failed")
want(abs(rows[4]["DAF"] - 1.8252) < 2e-3, "DAF at 30 m/s %s, paper_hard.json gives 1.8252" % rows[4]["DAF"])
want(abs(rows[4]["max_dynamic_force"] - 377.2e3) < 1e3, "force at 30 m/s %s" % rows[4]["max_dynamic_force"])
want(js["metrics"]["DAF"]["max_values"] == {"vehicles[0].speed": 28}, "DAF peak at %s" % js["metrics"]["DAF"]["max_values"])
want(abs(js["metrics"]["DAF"]["max"] - 2.0366) < 2e-3, "peak DAF %s, the full sweep gives 2.0366 at 28 m/s" % js["metrics"]["DAF"]["max"])
want(rows[0]["min_contact_force"] > 0 > rows[4]["min_contact_force"], "bilateral force sign")
want((js["cases"], js["ok"], js["failed"]) == (5, 5, 0), "counts")
' && echo "ok: sweep_speed (26..30 m/s: the DAF peaks at 28 m/s, 1.8252 at 30 m/s)"

# sweep_pothole: 2 of its 125 cases; 4 cm x 0.6 m at 20 m/s is quarter_car_pothole.json
run sweep_pothole pothole --set 'sweep.axes[0].values=[0.02, 0.04]' \
    --set 'sweep.axes[1].values=[0.6]' --set 'sweep.axes[2].values=[20]' &&
    check pothole '
want(len(rows) == 2, "%d rows" % len(rows))
a, b = rows
want((a["liftoffs"], b["liftoffs"]) == (0, 1), "liftoffs %s %s" % (a["liftoffs"], b["liftoffs"]))
want(b["min_contact_force"] == 0 and a["min_contact_force"] > 15e3, "min_contact_force %s %s" % (a["min_contact_force"], b["min_contact_force"]))
want(abs(b["max_dynamic_force"] - 59.35e3) < 0.1e3, "4 cm pothole: %s, quarter_car_pothole.json gives 59.35 kN" % b["max_dynamic_force"])
want(abs(a["DAF"] - 1.2221) < 1e-3 and abs(b["DAF"] - a["DAF"]) < 1e-9, "DAF %s %s" % (a["DAF"], b["DAF"]))
' && echo "ok: sweep_pothole (a 4 cm pothole lifts the tyre off, 2 cm does not)"

# sweep_monte_carlo: the first 3 of its 100 roads; their seeds follow from the documented
# generator (docs/sweep.md), and the rows are the same on 1 and 2 threads
if run sweep_monte_carlo mc1 --set sweep.monte_carlo.count=3 --threads 1 &&
    run sweep_monte_carlo mc2 --set sweep.monte_carlo.count=3 --threads 2; then
    cmp -s mc1/sweep.csv mc2/sweep.csv || fail "sweep_monte_carlo: sweep.csv differs on 1 and 2 threads"
    check mc1 '
want([r["road.seed"] for r in rows] == [929970, 330982, 519290], "seeds %s" % [r["road.seed"] for r in rows])
want(abs(rows[0]["DAF"] - 1.41945) < 2e-3, "case 0 DAF %s" % rows[0]["DAF"])
d = js["metrics"]["DAF"]
want(all(k in d for k in ("mean", "std", "p05", "median", "p95", "count")), "DAF statistics %s" % sorted(d))
want(d["count"] == 3 and d["min"] <= d["p05"] <= d["median"] <= d["p95"] <= d["max"], "order %s" % d)
want(js["sweep"]["monte_carlo"] == {"count": 3, "seed": 1, "vary": [{"key": "road.seed", "integers": [1, 1000000]}]}, "study %s" % js["sweep"])
want(all(r["liftoffs"] == 0 for r in rows), "lift-off on a class C road")
' && echo "ok: sweep_monte_carlo (3 roads, the documented seeds, same rows on 1 and 2 threads)"
fi

# rail_hslm: HSLM-A10 around its second-order resonance v = n0 D / 2 = 8 x 27 / 2 =
# 108 m/s (388.8 km/h), the rail section's trains and speeds cut to A10 at 380..400 km/h:
# the grid's 380, 390, 400 and the refinement's 380.8 .. 396.8 every 2 km/h. The largest
# midspan acceleration: 14.15 m/s^2 at 390 km/h on the grid, 14.23 at 390.8 (docs/rail.md;
# 1e-3 relative: the integrator's 4 digits)
run rail_hslm rail --set 'rail.trains=["A10"]' \
    --set 'rail.speeds_kmh={"from": 380, "to": 400, "step": 10}' &&
    check rail '
v = [round(r["vehicles[0].speed"] * 3.6, 6) for r in rows]
a = dict(zip(v, [r["max_abs_a@7.5"] for r in rows]))
want(len(rows) == 12 and all(r["status"] == "ok" for r in rows), "rows %s" % len(rows))
want(v == [380, 380.8, 382.8, 384.8, 386.8, 388.8, 390, 390.8, 392.8, 394.8, 396.8, 400], "speeds %s" % v)
want(abs(a[390] - 14.1498) < 1.5e-2, "A10 at 390 km/h: %s m/s^2" % a[390])
want(abs(a[390.8] - 14.2281) < 1.5e-2, "A10 at 390.8 km/h: %s m/s^2" % a[390.8])
want(max(a, key=a.get) == 390.8, "the peak is not at 390.8 km/h: %s" % a)
want(a[390.8] > 3.5, "below the ballasted-track limit")
' && echo "ok: rail_hslm (A10 peaks at 390.8 km/h, 14.23 m/s^2)"

finish
