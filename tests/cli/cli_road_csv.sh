#!/usr/bin/env bash
# simulate writes the road it used as road.csv (hardening issue, item 13), so that an
# ISO 8608 class can be checked: the displacement PSD estimated from road.csv, scaled to
# n0 = 0.1 cycles/m by the waviness 2, must give the class's Gd(n0) (ISO 8608 Table 1:
# C 256e-6 m^3, D 1024e-6 m^3, the geometric means of the classes, which are a factor 2
# wide either way). The periodogram of a 355 m record has 160 bins in 0.05..0.5 cycles/m,
# where the 0.24 m tyre patch costs under 5 % of the power; their mean has a relative
# scatter of about 1/sqrt(160) = 8 %: the tolerance is 25 % (3 sigma). Measured: 263e-6
# (seed 2024), 251e-6 (7), 255e-6 (99) for class C. A smooth road writes no road.csv, and
# none is left from an earlier run.
# Usage: bash cli_road_csv.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
EX="$SRC/examples/iso_road_class_c.json"
LONG=(--set vehicles[0].position=-300 --set simulate.plots=false --set simulate.output_step=0.01)

for cls in C D; do
    "$MLPV" simulate "$EX" -o "$cls" -q "${LONG[@]}" --set road.class=$cls || fail "$cls: exit $?"
    [ -s "$cls/road.csv" ] || fail "$cls: no road.csv"
done
python3 - <<'EOF' || fail "ISO 8608 class from road.csv (above)"
import csv, math
GD = {"C": 256e-6, "D": 1024e-6}
for cls, gd in GD.items():
    rows = list(csv.reader(open(cls + "/road.csv")))
    assert rows[0] == ["x", "h"], rows[0]
    x = [float(r[0]) for r in rows[1:]]
    h = [float(r[1]) for r in rows[1:]]
    n, dx = len(h), x[1] - x[0]
    assert all(abs((x[i + 1] - x[i]) - dx) < 1e-9 for i in range(n - 1)), "uneven x"
    # the stretch the tyre covered: from its start at -300 m to the end of the run
    assert x[0] == -300 and x[-1] > 30, (x[0], x[-1])
    mu = sum(h) / n
    h = [v - mu for v in h]
    length = n * dx
    vals = []
    for k in range(1, n // 2):
        f = k / length
        if not 0.05 <= f <= 0.5:
            continue
        w = 2 * math.pi * k / n
        re = sum(h[i] * math.cos(w * i) for i in range(n))
        im = sum(h[i] * math.sin(w * i) for i in range(n))
        G = 2 * (re * re + im * im) * dx / n  # one-sided displacement PSD, m^3
        vals.append(G * (f / 0.1) ** 2)
    est = sum(vals) / len(vals)
    print("class %s: Gd(n0) from road.csv %.4g m^3 over %d bins, ISO 8608 %.4g (%+.1f %%)"
          % (cls, est, len(vals), gd, 100 * (est / gd - 1)))
    assert abs(est / gd - 1) <= 0.25, (cls, est, gd)
EOF

# a smooth road: no road.csv, and an earlier run's is removed
mkdir -p S && echo old >S/road.csv
"$MLPV" simulate "$SRC/examples/paper_hard.json" -o S -q --set simulate.plots=false || fail "smooth: exit $?"
[ -e S/road.csv ] && fail "smooth road: road.csv left"

finish
