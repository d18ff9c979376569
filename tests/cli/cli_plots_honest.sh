#!/usr/bin/env bash
# Plots that do not mislead (hardening issue, item 12):
#  - heatmap.png: a cell per grid point at the real speeds, each speed's band reaching
#    halfway to its neighbours (uneven speeds leave no white gap), on a colour scale
#    symmetric about 0 (white = marginal, blue stable, red unstable);
#  - rootloci.png with a speed axis names the speed it shows;
#  - simulate.png: the deck acceleration at the output points, and the lift-off
#    intervals shaded in the contact-force panel, as many as simulate.json counts;
#  - piers marked on multi-span plots (positions.png, envelope.png);
#  - a multiplot has a row per panel (envelope.png had a blank third row);
#  - a legend of many curves (a train's axles) fits its panel.
# Usage: bash cli_plots_honest.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish

"$MLPV" analyze "$SRC/examples/tune_platoon.json" -o H -q --set platoon.count=1 \
    --set 'analyze={"grid": {"from": 0, "to": 40, "count": 41}, "speeds": [10, 12, 20, 40, 45, 60], "compute": ["eig"]}' ||
    fail "analyze: exit $?"
grep -q "root loci at 10 m/s" H/rootloci.gp || fail "rootloci.gp does not say which speed it shows"
python3 - <<'EOF' || fail "heatmap (above)"
import csv, re
gp = open("H/heatmap.gp").read()
speeds = [10, 12, 20, 40, 45, 60]
band = {}
for side in ("ylo", "yhi"):
    line = re.search(r"^%s\(v\) = (.*)$" % side, gp, re.M).group(1)
    band[side] = {float(a): float(b) for a, b in re.findall(r"v == ([-0-9.e+]+) \? ([-0-9.e+]+) :", line)}
for i, v in enumerate(speeds):
    lo, hi = band["ylo"][v], band["yhi"][v]
    assert lo < v < hi, (v, lo, hi)
    if i + 1 < len(speeds):  # no gap, no overlap: the bands tile the speed axis
        assert hi == band["ylo"][speeds[i + 1]] == (v + speeds[i + 1]) / 2, (v, hi, band["ylo"][speeds[i + 1]])
ab = [abs(float(r["abscissa"])) for r in csv.DictReader(open("H/analyze.csv"))]
lo, hi = map(float, re.search(r"set cbrange \[([-0-9.e+]+):([-0-9.e+]+)\]", gp).groups())
assert lo == -hi and abs(hi - max(ab)) <= 1e-9 * max(ab), (lo, hi, max(ab))
assert "0.5 \"#f7f7f7\"" in gp, "the middle of the palette (0) is not white"
print("heatmap: bands", [(band["ylo"][v], band["yhi"][v]) for v in speeds], "cbrange", lo, hi)
EOF

"$MLPV" simulate "$SRC/examples/quarter_car_pothole.json" -o Q -q --set road.height=0.06 || fail "simulate: exit $?"
python3 - <<'EOF' || fail "simulate.png (above)"
import csv, json, re
gp = open("Q/simulate.gp").read()
j = json.load(open("Q/simulate.json"))
rows = list(csv.DictReader(open("Q/simulate.csv")))
head = list(rows[0].keys())
assert "deck acceleration" in gp, "no acceleration panel"
panel = gp[gp.index('set ylabel "deck acceleration'):gp.index('set ylabel "contact force')]
cols = re.findall(r"using 1:2 with lines lw 1.2 title '([^']*)'", panel)
assert cols == ["a@5", "a@10", "a@15"], cols
bands = [tuple(map(float, b)) for b in re.findall(r"set object 1\d\d rectangle from first ([-0-9.e+]+), graph 0 to first ([-0-9.e+]+)", gp)]
assert len(bands) == j["solver"]["liftoffs"] >= 1, (bands, j["solver"]["liftoffs"])
# every row with the tyre in the air (W1 = 0) lies in a band
air = [float(r["t"]) for r in rows if float(r["W1"]) == 0]
assert air and all(any(a <= t <= b for a, b in bands) for t in air), (bands, air[:3], air[-3:])
print("lift-off bands", bands, "rows in the air", len(air))
EOF
# piers on a multi-span bridge (three spans 12 + 20 + 15.5 m: piers at 12 and 32 m),
# found from the mode shapes, marked in positions.png and envelope.png; none on one span
"$MLPV" simulate "$SRC/examples/two_span_bridge.json" -o P -q --set 'bridge.spans=[12, 20, 15.5]' \
    --set 'simulate.points={"from": 0, "to": 47.5, "count": 11}' || fail "three spans: exit $?"
python3 - <<'EOF' || fail "piers (above)"
import re
for f, pat in (("P/positions.gp", r'set label "pier" at graph 0.02, first ([-0-9.e+]+)'),
               ("P/envelope.gp", r'set label \d+ "pier" at first ([-0-9.e+]+),')):
    x = [float(v) for v in re.findall(pat, open(f).read())]
    assert len(x) == 2 and abs(x[0] - 12) < 1e-6 and abs(x[1] - 32) < 1e-6, (f, x)
    print(f, "piers at", x)
EOF
grep -q '"pier"' Q/positions.gp && fail "a single span has a pier in positions.gp"
# every multiplot has as many rows as it draws panels (envelope.png had an empty third)
python3 - <<'EOF' || fail "multiplot rows (above)"
import glob, re
for f in sorted(glob.glob("[HQP]/*.gp")):
    gp = open(f).read()
    m = re.search(r"set multiplot layout (\d+),1", gp)
    if not m: continue
    body = gp[m.end():gp.index("unset multiplot")]
    panels = len(re.findall(r"^plot ", body, re.M))
    assert panels == int(m.group(1)), (f, "layout", m.group(1), "panels", panels)
    print(f, "rows", panels)
EOF
# a train's 50 axles: every axle drawn, the key names the first and the last and says how
# many more (50 names overflowed the panel), in the force panel and in positions.png
"$MLPV" simulate "$SRC/examples/train_hslm_a1.json" -o T -q || fail "train: exit $?"
python3 - <<'EOF' || fail "train legends (above)"
import re
for f, start in (("T/simulate.gp", 'set ylabel "contact force'), ("T/positions.gp", "plot ")):
    gp = open(f).read()
    panel = gp[gp.index(start):]
    panel = panel[panel.index("plot "):].split("unset multiplot")[0]
    curves = re.findall(r"'simulate_plot.bin' [^\n]* with lines [^\n]*?(title '[^']*'|notitle)", panel)
    named = [c for c in curves if c != "notitle"]
    assert len(curves) == 50, (f, len(curves))
    assert named == ["title 'W1: vehicle 1, axle 1'", "title 'W50: vehicle 1, axle 50'"], (f, named)
    assert 'title "... 48 more"' in panel, f
    print(f, "curves", len(curves), "named", len(named))
EOF
if command -v gnuplot >/dev/null; then
    for f in H/heatmap.png H/rootloci.png Q/simulate.png P/positions.png P/envelope.png; do [ -s "$f" ] || fail "$f not drawn"; done
fi

finish
