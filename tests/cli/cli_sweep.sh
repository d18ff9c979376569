#!/usr/bin/env bash
# mlpv sweep end to end: a 3-case sweep equals three mlpv simulate runs to the last digit;
# the same rows for any number of threads; a sweep killed part way (SIGKILL) then --resume
# writes the same files as an uninterrupted run; a failed case is recorded with its message
# and the others complete (exit 1); a bad axis key is exit 2 before any case runs; a rerun
# without --resume keeps an unfinished journal; simulate --no-plots.
# Usage: bash cli_sweep.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish

# The paper's hard platoon with a sweep section (the example's last line is its closing brace).
scenario() { # FILE SWEEP_JSON
    sed '$ d' "$SRC/examples/paper_hard.json" >"$1"
    printf ', "sweep": %s\n}\n' "$2" >>"$1"
}

# sweep.json without what says how it ran (seconds, threads, ranks, resumed)
json_core() {
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))
for k in ("seconds","threads","ranks","resumed"): d.pop(k, None)
print(json.dumps(d, sort_keys=True))' "$1"
}

# 1. three cases against three mlpv simulate runs
scenario "$TMP/s3.json" '{ "axes": [ { "key": "vehicles[0].speed", "values": [20, 27.5, 30] } ] }'
"$MLPV" sweep "$TMP/s3.json" -o "$TMP/s3" -q --threads 2 || fail "3-case sweep exit $?"
for v in 20 27.5 30; do
    "$MLPV" simulate "$TMP/s3.json" --set vehicles[0].speed=$v -o "$TMP/sim$v" -q --no-plots ||
        fail "simulate at $v exit $?"
done
python3 - "$TMP" <<'EOF' || fail "sweep.csv differs from the simulate runs (see above)"
import csv, json, sys
tmp = sys.argv[1]
rows = list(csv.DictReader(open(tmp + "/s3/sweep.csv")))
assert [r["case"] for r in rows] == ["0", "1", "2"], rows
for r, v in zip(rows, ["20", "27.5", "30"]):
    assert r["vehicles[0].speed"] == v and r["status"] == "ok" and r["message"] == "", r
    d = json.load(open(f"{tmp}/sim{v}/simulate.json"))
    # simulate.json holds the doubles exactly (cJSON: %.17g when needed): equal, bit for bit
    exact = {"DAF": d["DAF"], "max_dynamic_force": max(d["max_dynamic_force"].values()),
             "min_contact_force": min(d["min_W"].values()), "liftoffs": d["solver"]["liftoffs"]}
    for x in ("5", "10", "15"):
        exact["max_w@" + x] = d["max_w"]["w@" + x]
        exact["min_w@" + x] = d["min_w"]["w@" + x]
    for k, want in exact.items():
        assert float(r[k]) == float(want), (v, k, r[k], want)
    # max |a| from simulate.csv, which prints 10 significant digits: equal to those
    sim = list(csv.DictReader(open(f"{tmp}/sim{v}/simulate.csv")))
    for x in ("5", "10", "15"):
        a = max(abs(float(s["a@" + x])) for s in sim)
        assert float("%.10g" % float(r["max_abs_a@" + x])) == a, (v, x, r["max_abs_a@" + x], a)
print("3 cases equal to the simulate runs")
EOF

# 2. threads: the same bytes with 1 and 2 threads
"$MLPV" sweep "$TMP/s3.json" -o "$TMP/s3t1" -q --threads 1 || fail "threads 1 exit $?"
cmp -s "$TMP/s3/sweep.csv" "$TMP/s3t1/sweep.csv" || fail "sweep.csv differs between 1 and 2 threads"
[ "$(json_core "$TMP/s3/sweep.json")" = "$(json_core "$TMP/s3t1/sweep.json")" ] ||
    fail "sweep.json differs between 1 and 2 threads"
[ -e "$TMP/s3/sweep.journal" ] && fail "the journal is left after a complete sweep"

# 3. killed part way, then --resume: the same files as an uninterrupted run
scenario "$TMP/long.json" '{ "axes": [ { "key": "vehicles[0].speed", "from": 10, "to": 40, "count": 60 } ] }'
"$MLPV" sweep "$TMP/long.json" -o "$TMP/ref" -q --threads 2 || fail "uninterrupted sweep exit $?"
# kill_after_rows DIR N: start the sweep, SIGKILL it once its journal holds N rows
kill_after_rows() {
    rm -rf "$1"
    "$MLPV" sweep "$TMP/long.json" -o "$1" -q --threads 1 &
    local pid=$! i=0
    while [ $i -lt 3000 ] && kill -0 $pid 2>/dev/null; do
        [ -f "$1/sweep.journal" ] && [ "$(wc -l <"$1/sweep.journal")" -ge $(($2 + 2)) ] && break
        sleep 0.01
        i=$((i + 1))
    done
    kill -KILL $pid 2>/dev/null
    wait $pid 2>/dev/null
}
kill_after_rows "$TMP/cut" 5
rows=$(($(wc -l <"$TMP/cut/sweep.journal") - 2))
killed=0
[ "$rows" -ge 5 ] && [ "$rows" -lt 60 ] && killed=1
if [ $killed = 1 ]; then
    [ -e "$TMP/cut/sweep.csv" ] && fail "a killed sweep left a sweep.csv"
    out=$("$MLPV" sweep "$TMP/long.json" -o "$TMP/cut" --threads 2 --resume 2>&1)
    rc=$?
    [ $rc -eq 0 ] || fail "--resume exit $rc: $out"
    echo "$out" | grep -q "read back" || fail "--resume does not say what it read back: $out"
    cmp -s "$TMP/ref/sweep.csv" "$TMP/cut/sweep.csv" || fail "resumed sweep.csv differs from the uninterrupted one"
    [ "$(json_core "$TMP/ref/sweep.json")" = "$(json_core "$TMP/cut/sweep.json")" ] ||
        fail "resumed sweep.json differs from the uninterrupted one"
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert 0 < d["resumed"] < 60, d["resumed"]' \
        "$TMP/cut/sweep.json" || fail "sweep.json resumed count"
    echo "killed after $rows rows; resumed to the same files"
else
    fail "could not kill the sweep part way ($rows rows in its journal)"
fi

# 4. a rerun without --resume keeps an unfinished journal
kill_after_rows "$TMP/j" 2
if [ -f "$TMP/j/sweep.journal" ]; then
    before=$(md5sum <"$TMP/j/sweep.journal")
    out=$("$MLPV" sweep "$TMP/long.json" -o "$TMP/j" -q 2>&1)
    rc=$?
    [ $rc -eq 2 ] || fail "a rerun over an unfinished journal: exit $rc (expected 2)"
    echo "$out" | grep -q -- "--resume" || fail "the refusal does not mention --resume: $out"
    [ "$(md5sum <"$TMP/j/sweep.journal")" = "$before" ] || fail "the refusal changed the journal"
    # another sweep (another --set) cannot resume this journal
    out=$("$MLPV" sweep "$TMP/long.json" -o "$TMP/j" -q --resume --set gravity=9.8 2>&1)
    [ $? -eq 2 ] && echo "$out" | grep -q "another sweep" ||
        fail "resuming with other overrides is not refused: $out"
fi

# 5. a failed case: recorded with its message, the others complete, exit 1
scenario "$TMP/f.json" '{ "axes": [ { "key": "simulate.max_steps", "values": [1000000, 1000, 2000000] } ] }'
out=$("$MLPV" sweep "$TMP/f.json" -o "$TMP/f" --threads 2 2>&1)
rc=$?
[ $rc -eq 1 ] || fail "a failed case: exit $rc (expected 1): $out"
echo "$out" | grep -q "1 of 3 cases failed" || fail "no count of failed cases: $out"
python3 - "$TMP/f" <<'EOF' || fail "failed case row (see above)"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
assert [r["status"] for r in rows] == ["ok", "failed", "ok"], rows
assert "budget" in rows[1]["message"], rows[1]["message"]
assert rows[1]["DAF"] == "" and rows[0]["DAF"] == rows[2]["DAF"] != "", rows
d = json.load(open(sys.argv[1] + "/sweep.json"))
assert d["cases"] == 3 and d["ok"] == 2 and d["failed"] == 1, d
assert d["failures"][0]["case"] == 1 and "budget" in d["failures"][0]["message"], d["failures"]
assert d["metrics"]["DAF"]["count"] == 2, d["metrics"]["DAF"]
EOF

# 6. bad axis key, bad value: exit 2 before any case runs, naming the case and the key
scenario "$TMP/b.json" '{ "axes": [ { "key": "vehicles[0].sped", "values": [10, 20] } ] }'
out=$("$MLPV" sweep "$TMP/b.json" -o "$TMP/b" 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "bad axis key: exit $rc (expected 2)"
echo "$out" | grep -q "case 0 (vehicles\[0\].sped=10).*vehicles\[0\].sped" || fail "bad key message: $out"
[ -e "$TMP/b/sweep.csv" ] || [ -e "$TMP/b/sweep.journal" ] && fail "a bad sweep wrote files"
scenario "$TMP/b2.json" '{ "axes": [ { "key": "vehicles[0].mass", "values": [3e4, 2e4, -1, 1e4] } ] }'
out=$("$MLPV" sweep "$TMP/b2.json" -o "$TMP/b2" 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "bad value: exit $rc (expected 2)"
echo "$out" | grep -q "case 2 (vehicles\[0\].mass=-1)" || fail "bad value message: $out"
scenario "$TMP/b3.json" '{ "axes": [ { "key": "vehicles[0].speed", "from": 10, "to": 40 } ] }'
out=$("$MLPV" sweep "$TMP/b3.json" -o "$TMP/b3" 2>&1)
[ $? -eq 2 ] && echo "$out" | grep -q "sweep.axes\[0\].count: is required" ||
    fail "missing count: $out"
scenario "$TMP/b5.json" '{ "axes": [ { "key": "bridge.length", "values": [20, 30] } ] }'
out=$("$MLPV" sweep "$TMP/b5.json" -o "$TMP/b5" --set 'simulate.points=[10]' 2>&1)
[ $? -eq 0 ] || fail "bridge.length with explicit points: $out"
scenario "$TMP/b6.json" '{ "axes": [ { "key": "simulate.points", "values": [[5, 10, 15], [10]] } ] }'
out=$("$MLPV" sweep "$TMP/b6.json" -o "$TMP/b6" 2>&1)
[ $? -eq 2 ] && echo "$out" | grep -q "case 1 (simulate.points=\[10\]).*simulate.points: the output points differ" ||
    fail "points that change with the case: $out"
echo "$out" | grep -q "(the sweep) " && fail "trailing space after (the sweep): $out"
out=$("$MLPV" sweep "$SRC/examples/paper_hard.json" -o "$TMP/b4" 2>&1)
[ $? -eq 2 ] && echo "$out" | grep -q "no sweep section" || fail "no sweep section: $out"

# 7. simulate --no-plots: no PNG, no script, and none left from an earlier run
"$MLPV" simulate "$SRC/examples/moving_force.json" -o "$TMP/np" -q || fail "simulate exit $?"
"$MLPV" simulate "$SRC/examples/moving_force.json" -o "$TMP/np" -q --no-plots || fail "--no-plots exit $?"
ls "$TMP/np" | grep -q -E '\.(png|gp)$' && fail "--no-plots left plots: $(ls "$TMP/np")"
[ -s "$TMP/np/simulate.csv" ] || fail "--no-plots wrote no simulate.csv"
"$MLPV" simulate "$SRC/examples/moving_force.json" -o "$TMP/np2" -q --set simulate.plots=false ||
    fail "simulate.plots=false exit $?"
ls "$TMP/np2" | grep -q -E '\.(png|gp)$' && fail "simulate.plots=false drew plots"

# 8. sweep --no-plots: no PNG, no script, none left from an earlier run; the same rows
"$MLPV" sweep "$TMP/s3.json" -o "$TMP/s3" -q --threads 2 --no-plots || fail "sweep --no-plots exit $?"
ls "$TMP/s3" | grep -q -E '\.(png|gp|dat)$' && fail "sweep --no-plots left plots: $(ls "$TMP/s3")"
cmp -s "$TMP/s3/sweep.csv" "$TMP/s3t1/sweep.csv" || fail "sweep.csv changed with --no-plots"

finish
