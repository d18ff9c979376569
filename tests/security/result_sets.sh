#!/usr/bin/env bash
# A run's files belong together (hardening issue, item 6): every command writes into a
# staging folder DIR/.mlpv-run.XXXXXX and moves the files into DIR only once all are
# complete (src/io/stage.h). A run that fails part way leaves DIR byte for byte as it was:
# a plot that fails (a fake gnuplot, found first in PATH, that draws the first plot and
# fails the second), a result name taken by a folder, a move that fails after the first
# file (MLPV_TEST_STAGE_FAIL, the test-only hook of stage.h). A run that succeeds leaves no
# staging folder, prints and records DIR (never the staging folder), removes what an
# earlier run wrote and it does not (eig.csv, rootloci.* without eig), and its kept .gp
# scripts still draw from DIR.
# Usage: bash result_sets.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/common.sh" "$@"
scenario "sets" >s.json
REAL_GNUPLOT=$(command -v gnuplot || true)

# Every file below D (hidden ones too) with its checksum: what "as it was" compares.
state() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 -r md5sum; find . | sort); }
no_stage() { ! ls -A "$1" | grep -q '^\.mlpv-run\.'; }

# --- a successful run: no staging folder, DIR in what is printed and written ---
"$MLPV" simulate s.json -o D >ok.out 2>ok.err || fail "simulate: exit $?"
no_stage D || fail "a successful simulate left $(ls -A D)"
grep -q "wrote D/simulate.csv" ok.out || fail "the printed path is not D: $(cat ok.out)"
if grep -rq 'mlpv-run' ok.out ok.err D; then fail "the staging folder is named in the output or a file"; fi
for f in simulate.csv simulate.json road.csv; do [ -s D/$f ] || fail "simulate wrote no $f"; done
ok "a successful run: files in D, no staging folder, D printed"

if [ -n "$REAL_GNUPLOT" ]; then
    # the kept scripts draw again inside DIR (they name their data by plain names)
    cp -r D redraw && rm -f redraw/*.png
    for g in simulate positions; do
        (cd redraw && "$REAL_GNUPLOT" $g.gp) 2>redraw.err || fail "gnuplot $g.gp in DIR: $(cat redraw.err)"
        [ -s redraw/$g.png ] || fail "gnuplot $g.gp in DIR drew no $g.png"
    done
    ok "the kept .gp scripts still draw from DIR"

    # --- a plot that fails: every gnuplot but the first exits 1 (they run at the same
    # time: mkdir, atomic, picks the first); a gnuplot started early and fed the scripts
    # on its standard input (simulate: gnuplot_run.h, a session) draws the first script
    # and gets an unknown command instead of the second ---
    mkdir fake
    cat >fake/gnuplot <<EOF
#!/bin/sh
touch "$TMP/fake/ran.\$\$"
if [ \$# -eq 0 ]; then
    awk '/^load /{ if (++n == 2) { print "fake_gnuplot_refuses_a_second_plot"; next } } { print; fflush() }' |
        "$REAL_GNUPLOT"
    exit
fi
mkdir "$TMP/fake/first" 2>/dev/null && exec "$REAL_GNUPLOT" "\$@"
echo "fake gnuplot: refusing a second plot" >&2
exit 1
EOF
    chmod +x fake/gnuplot
    before=$(state D)
    PATH="$TMP/fake:$PATH" "$MLPV" simulate s.json -o D --set vehicles[0].speed=15 -q 2>plot.err
    rc=$?
    [ $rc -eq 1 ] || fail "failed plot: exit $rc, expected 1 ($(cat plot.err))"
    grep -q 'gnuplot positions.gp failed' plot.err ||
        fail "failed plot: the message does not name gnuplot and the second script: $(cat plot.err)"
    [ "$(state D)" = "$before" ] || fail "a failed plot changed D: $(diff <(echo "$before") <(state D))"
    if grep -q 'mlpv-run' plot.err; then fail "the message names the staging folder: $(cat plot.err)"; fi
    rm -rf fake/ran.* fake/first
    "$MLPV" analyze s.json -o A -q || fail "analyze: exit $?"
    before=$(state A)
    PATH="$TMP/fake:$PATH" "$MLPV" analyze s.json -o A --set vehicles[0].speed=15 -q 2>aplot.err
    [ $? -eq 1 ] || fail "analyze, failed plot: exit not 1 ($(cat aplot.err))"
    [ "$(state A)" = "$before" ] || fail "a failed analyze plot changed A"
    ok "a plot that fails part way leaves DIR as it was (simulate, analyze)"

    # --- SIGTERM while gnuplot draws (in the background, as the CSV is written): the
    # child is stopped, the staging folder removed, DIR as it was ---
    mkdir slow
    printf '#!/bin/sh\necho $$ >"%s/slow/pid"\nexec sleep 60\n' "$TMP" >slow/gnuplot
    chmod +x slow/gnuplot
    before=$(state D)
    PATH="$TMP/slow:$PATH" "$MLPV" simulate s.json -o D -q --set vehicles[0].speed=15 2>term.err &
    pid=$!
    for _ in $(seq 1 300); do [ -s slow/pid ] && break; sleep 0.1; done
    [ -s slow/pid ] || fail "the slow gnuplot never started"
    sleep 0.3
    kill -TERM "$pid"
    wait "$pid"
    rc=$?
    [ $rc -eq 143 ] || fail "SIGTERM while drawing: exit $rc, expected 143 ($(cat term.err))"
    no_stage D || fail "SIGTERM while drawing left $(ls -A D)"
    [ "$(state D)" = "$before" ] || fail "SIGTERM while drawing changed D"
    gp_pid=$(cat slow/pid)
    if kill -0 "$gp_pid" 2>/dev/null; then
        fail "the gnuplot child $gp_pid still runs"
        kill "$gp_pid"
    fi
    ok "SIGTERM while gnuplot draws: child stopped, no staging folder, DIR as it was"
else
    echo "skip: no gnuplot, the plot failure and redraw cases are not run"
fi

# --- a move that fails part way: those moved are put back. In name order the set is
# positions.gp, positions.png, road.csv, simulate.csv, ...: the 5th fails after simulate.csv
# (different at 15 m/s) has replaced the earlier one ---
before=$(state D)
MLPV_TEST_STAGE_FAIL=5 "$MLPV" simulate s.json -o D --set vehicles[0].speed=15 -q 2>move.err
rc=$?
[ $rc -eq 1 ] && grep -q 'cannot move' move.err || fail "failed move: exit $rc, $(cat move.err)"
[ "$(state D)" = "$before" ] || fail "a failed move changed D: $(diff <(echo "$before") <(state D))"
MLPV_TEST_STAGE_FAIL=1 "$MLPV" simulate s.json -o D --set vehicles[0].speed=15 -q 2>/dev/null
[ "$(state D)" = "$before" ] || fail "a failed first move changed D"
# into a fresh folder: the files that moved are taken away again
mkdir E
MLPV_TEST_STAGE_FAIL=3 "$MLPV" simulate s.json -o E -q 2>/dev/null
[ -z "$(ls -A E)" ] || fail "a failed move into an empty folder left: $(ls -A E)"
ok "a move that fails part way puts back what moved"

# --- a result name that is a folder: refused before anything moves ---
rm -f D/simulate.json && mkdir D/simulate.json && touch D/simulate.json/keep
before=$(state D)
"$MLPV" simulate s.json -o D -q 2>dir.err
rc=$?
[ $rc -eq 1 ] && grep -q 'is a folder' dir.err || fail "folder at simulate.json: exit $rc, $(cat dir.err)"
grep -q 'D/simulate.json' dir.err || fail "the message does not name D/simulate.json: $(cat dir.err)"
[ "$(state D)" = "$before" ] || fail "a refused run changed D"
ok "a result name taken by a folder: nothing moved"

# --- analyze without eig after one with it: no eig.csv, no root loci ---
"$MLPV" analyze s.json -o A -q || fail "analyze: exit $?"
[ -s A/eig.csv ] || fail "analyze with eig wrote no eig.csv"
"$MLPV" analyze s.json -o A -q --set 'analyze.compute=["h2"]' >/dev/null || fail "analyze without eig: exit $?"
for f in eig.csv rootloci.png rootloci.gp heatmap.png; do
    [ "$f" = heatmap.png ] && continue # the speed axis is still there: kept
    [ ! -e A/$f ] || fail "analyze without eig left $f"
done
[ -s A/analyze.csv ] && no_stage A || fail "analyze without eig: $(ls -A A)"
before=$(state A)
MLPV_TEST_STAGE_FAIL=2 "$MLPV" analyze s.json -o A -q 2>/dev/null
[ $? -eq 1 ] && [ "$(state A)" = "$before" ] || fail "analyze: a failed move changed A"
ok "analyze: one run's files, the failed one's none"

# --- sweep: the same, and its journal stays in DIR ---
sed 's/^  "tune"/  "sweep": { "axes": [ { "key": "vehicles[0].speed", "values": [10, 20] } ] },\n  "tune"/' s.json >sw.json
"$MLPV" sweep sw.json -o W -q --threads 1 || fail "sweep: exit $?"
[ -s W/sweep.csv ] && no_stage W && [ ! -e W/sweep.journal ] || fail "sweep: $(ls -A W)"
before=$(state W)
MLPV_TEST_STAGE_FAIL=2 "$MLPV" sweep sw.json -o W -q --threads 1 --set vehicles[0].body_mass=3000 2>sw.err
rc=$?
[ $rc -eq 1 ] || fail "sweep, failed move: exit $rc ($(cat sw.err))"
[ -s W/sweep.journal ] || fail "sweep, failed move: no journal kept for --resume"
rm -f W/sweep.journal
[ "$(state W)" = "$before" ] || fail "sweep: a failed move changed W"
ok "sweep: a failed move leaves the earlier results and keeps the journal"

finish
