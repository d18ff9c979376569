#!/usr/bin/env bash
# The plots read plot-sized data (perf issue, item 5): simulate.gp and positions.gp draw
# every curve from simulate_plot.bin, per curve the smallest and largest sample of each of
# 1000 time bins (src/io/plot_data.h), not from simulate.csv. Checked against simulate.csv
# for a train (50 axles, 3006 rows) and the paper's platoon at a 0.1 ms output step
# (36671 rows): every curve of both scripts is there, at most 2002 points, times
# increasing, every point is a row of the CSV (its time, its value), and each curve's
# maximum and minimum are exactly the CSV column's. The CSV has 10 significant digits
# (%.10g) and the data file the doubles themselves, so "equal" is the CSV's rounding: half
# a unit in the 10th digit, at most 5e-10 of the value (bound 5.01e-10 |value|). The data
# file holds each curve in its axis's unit (deflection mm, force kN: the CSV's m and N
# times 1000 and over 1000, one more rounding of 1.1e-16, inside the bound), and every
# curve is read as `using 1:2` (no per-point expression for gnuplot to evaluate).
# Usage: bash cli_plot_data.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish

"$MLPV" simulate "$SRC/examples/train_hslm_a1.json" -o T -q || fail "train: exit $?"
"$MLPV" simulate "$SRC/examples/paper_hard.json" -o H -q --set simulate.output_step=1e-4 ||
    fail "platoon: exit $?"
for d in T H; do
    python3 - "$d" <<'EOF' || fail "$d: plot data (above)"
import csv, re, struct, sys
d = sys.argv[1]
rows = list(csv.reader(open(d + "/simulate.csv")))
head, data = rows[0], [[float(v) for v in r] for r in rows[1:]]
col = {h: i for i, h in enumerate(head)}
t = [r[0] for r in data]
tindex = {v: k for k, v in enumerate(t)}
raw = open(d + "/simulate_plot.bin", "rb").read()
src = r"'simulate_plot\.bin' binary skip=(\d+) record=(\d+) format='%float64%float64' using 1:2 with lines [^'\n]*?(?:title '([^']*)'|notitle)"
checked = 0
for gp in ("simulate.gp", "positions.gp"):
    curves = re.findall(src, open(d + "/" + gp).read())
    names = []
    for skip, count, title in curves:
        skip, count = int(skip), int(count)
        name = title.split(":")[0]  # w@5, a@10, W3 (a legend 'W3: vehicle 1, axle 3')
        if not title:  # a legend of many curves names the first and the last: the next W
            name = re.sub(r"\d+$", lambda m: str(int(m.group()) + 1), names[-1])
        elif gp == "positions.gp": name = "pos" + name[1:]
        names.append(name)
        j = col[name]
        pts = struct.unpack("<%dd" % (2 * count), raw[skip:skip + 16 * count])
        ts, ys = pts[0::2], pts[1::2]
        assert count <= 2002 or len(t) <= 2002, (name, count)
        assert all(a < b for a, b in zip(ts, ts[1:])), (name, "times not increasing")
        unit = 1000.0 if name.startswith("w@") else 1e-3 if name.startswith("W") else 1.0
        col_v = [r[j] * unit for r in data]
        same = lambda a, b: abs(a - b) <= 5.01e-10 * abs(a)
        for tt, yy in zip(ts, ys):  # a real row: its time and its value
            k = tindex.get(float("%.10g" % tt))
            assert k is not None, (name, "time", tt, "is no row of the CSV")
            assert same(yy, col_v[k]), (name, tt, yy, col_v[k])
        for f in (max, min):
            assert same(f(ys), f(col_v)), (name, f.__name__, f(ys), f(col_v))
        checked += 1
    np_ = sum(h.startswith("w@") for h in head)
    m = sum(re.fullmatch(r"W\d+", h) is not None for h in head)
    want = ([h for h in head if h.startswith("w@")] + [h for h in head if h.startswith("a@")] +
            ["W%d" % (k + 1) for k in range(m)]) if gp == "simulate.gp" else ["pos%d" % (k + 1) for k in range(m)]
    assert names == want, (gp, names, want)
print(d, len(data), "rows,", checked, "curves: extremes exact, every point a row, at most",
      max(int(c) for c in re.findall(r"record=(\d+)", open(d + "/simulate.gp").read())), "points")
EOF
done
finish
