#!/usr/bin/env bash
# Work that cannot fit is refused before it starts (hardening issue, item 8): a
# simulation or an analysis grid whose memory or result files would pass 4 GB (cli.h
# CLI_SIZE_LIMIT) is exit 2 with "needs about N GB", at once and with no file written,
# unless --large is given. The estimates are checked against real runs: the CSV bytes and
# the peak memory per row of two smaller simulations, scaled to the refused one.
# Usage: bash cli_size_limit.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@" # the binary, a scratch folder, fail/finish
EX="$SRC/examples/paper_hard.json" # 5 vehicles, 3 points, 30 states, 3.67 s

# --- a simulation of 3.67e7 rows (output_step 1e-7): refused at once ---
timeout 60 "$MLPV" simulate "$EX" -o S --set simulate.output_step=1e-7 >s.out 2>s.err
rc=$?
[ "$rc" -eq 2 ] || fail "big simulate: exit $rc, expected 2 ($(cat s.err))"
grep -q "needs about .* GB of memory and .* GB of result files, above the 4 GB limit" s.err ||
    fail "big simulate: no 'needs N GB' message: $(cat s.err)"
grep -q -- "--large" s.err || fail "big simulate: the message does not name --large"
[ -z "$(ls -A S 2>/dev/null)" ] || fail "big simulate: files written: $(ls -A S)"

# --- the estimate against two real runs (linear in the rows) ---
mem() { # peak resident KB of a simulate run at output step $1 (no plots)
    /usr/bin/time -f "%M" "$MLPV" simulate "$EX" -o "R$1" -q --set simulate.output_step="$1" \
        --set simulate.plots=false 2>&1 >/dev/null | tail -n 1
}
if [ -x /usr/bin/time ]; then
    k1=$(mem 2e-4) k2=$(mem 2e-5)
else
    k1=0 k2=0
fi
[ -s R2e-4/simulate.csv ] && [ -s R2e-5/simulate.csv ] || fail "the reference runs wrote no simulate.csv"
python3 - "$k1" "$k2" <<'EOF' || fail "estimates (above)"
import json, os, re, sys
msg = open("s.err").read()
m = re.search(r"simulating ([0-9.e+]+) rows needs about ([0-9.]+) GB of memory and ([0-9.]+) GB", msg)
rows_big, mem_gb, file_gb = float(m.group(1)), float(m.group(2)), float(m.group(3))
r1 = json.load(open("R2e-4/simulate.json"))["rows"]
r2 = json.load(open("R2e-5/simulate.json"))["rows"]
s1, s2 = os.path.getsize("R2e-4/simulate.csv"), os.path.getsize("R2e-5/simulate.csv")
per_row = (s2 - s1) / (r2 - r1)
real_file = per_row * rows_big / 1e9
print("CSV: %.1f bytes per row, %.3g GB at %.3g rows; estimated %.3g GB" % (per_row, real_file, rows_big, file_gb))
# the estimate takes 17 bytes per cell (the longest %.10g): an upper bound, within 2x
assert real_file <= file_gb <= 2 * real_file, (real_file, file_gb)
k1, k2 = float(sys.argv[1]), float(sys.argv[2])
if k2 > k1 > 0:
    real_mem = (k2 - k1) * 1024 / (r2 - r1) * rows_big / 1e9
    print("memory: %.1f bytes per row, %.3g GB at %.3g rows; estimated %.3g GB" % ((k2 - k1) * 1024 / (r2 - r1), real_mem, rows_big, mem_gb))
    # the arrays of the result and of the summary; the estimate within 30 % of the slope
    assert 0.7 * real_mem <= mem_gb <= 1.3 * real_mem, (real_mem, mem_gb) # 1.12x under ASan
else:
    print("memory: /usr/bin/time missing, not compared")
EOF

# --- --large lets it start: the point is only that it is not refused, so it is stopped
#     by the step budget or, if slower (a sanitizer build), by timeout's SIGTERM ---
timeout 20 "$MLPV" simulate "$EX" -o L --large --set simulate.output_step=1e-7 \
    --set simulate.max_steps=1000 >l.out 2>l.err
rc=$?
{ [ "$rc" -eq 1 ] && grep -q "CVODE steps" l.err; } || [ "$rc" -eq 124 ] ||
    fail "--large: exit $rc, expected the step budget's exit 1 or the timeout ($(cat l.err))"
grep -q "needs about" l.err && fail "--large: still refused"
ls -A L 2>/dev/null | grep -q '\.tmp\.' && fail "--large: temporary files left"
echo "--large: exit $rc (not refused)"

# --- an analysis grid of 1e6 positions x 64 speeds: refused at once ---
SP=$(python3 -c 'print(list(range(1, 65)))')
timeout 60 "$MLPV" analyze "$EX" -o A --set analyze.grid.count=1000000 --set "analyze.speeds=$SP" >a.out 2>a.err
rc=$?
[ "$rc" -eq 2 ] || fail "big analyze: exit $rc, expected 2 ($(cat a.err))"
grep -q "1000000 positions x 64 speeds (30 states) needs about" a.err || fail "big analyze: message: $(cat a.err)"
[ -z "$(ls -A A 2>/dev/null)" ] || fail "big analyze: files written: $(ls -A A)"

finish
