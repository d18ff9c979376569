#!/usr/bin/env bash
# Input files are opened only when they are regular files of at most 256 MiB: a device
# (/dev/zero once read 2 GB), a FIFO (would wait for a writer), a directory or a larger
# file is refused at once, for the scenario and for each table it names (modes table,
# complex modes, road table) and the tuned file of export. A file that is not a scenario
# is not quoted in the message (it may be anybody's private text).
# Usage: bash bounded_reads.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/common.sh" "$@"
mkfifo fifo
truncate -s 300M big.csv # sparse: no disk used
mkdir adir

# refuse CASE WHAT FILE COMMAND...: exit 2 within 20 s, the message names FILE
refuse() {
    local what=$1 file=$2
    shift 2
    timeout 20 "$@" >r.out 2>r.err
    local rc=$?
    if [ $rc -ne 2 ]; then
        fail "$what ($file): exit $rc, expected 2: $(head -c 300 r.err)"
    elif ! grep -qF "$file" r.err; then
        fail "$what ($file): the message does not name it: $(cat r.err)"
    else
        ok "$what ($file): $(head -n 1 r.err)"
    fi
}
for f in /dev/zero fifo adir big.csv; do
    refuse "scenario" $f "$MLPV" simulate $f -q
    refuse "tuned file" $f "$MLPV" export $f --schedule x.csv -q
    printf '{ "name": "m", "bridge": { "model": "modes_table", "file": "%s", "frequencies": [2], "damping_ratio": 0.02, "mass_per_length": 1e4 }, "vehicles": [ { "model": "force", "mass": 1000, "position": 0, "speed": 20 } ] }' "$f" >mt.json
    refuse "modes table" $f "$MLPV" simulate mt.json -q
    printf '{ "name": "c", "bridge": { "model": "complex_modes", "file": "%s" }, "vehicles": [ { "model": "force", "mass": 1000, "position": 0, "speed": 20 } ] }' "$f" >cm.json
    refuse "complex modes" $f "$MLPV" simulate cm.json -q
    printf '{ "name": "r", "bridge": { "model": "simply_supported", "length": 20, "mass_per_length": 1e4, "first_frequency": 2, "damping_ratio": 0.02, "modes": 2 }, "vehicles": [ { "model": "force", "mass": 1000, "position": 0, "speed": 20 } ], "road": { "profile": "table", "file": "%s" } }' "$f" >rt.json
    refuse "road table" $f "$MLPV" simulate rt.json -q
done
# /proc files are regular but of size 0 and of any length: the line readers count bytes
for f in /proc/self/pagemap; do
    [ -r $f ] || continue
    printf '{ "name": "r", "bridge": { "model": "simply_supported", "length": 20, "mass_per_length": 1e4, "first_frequency": 2, "damping_ratio": 0.02, "modes": 2 }, "vehicles": [ { "model": "force", "mass": 1000, "position": 0, "speed": 20 } ], "road": { "profile": "table", "file": "%s" } }' "$f" >rt.json
    refuse "road table" $f "$MLPV" simulate rt.json -q
    grep -Eq "NUL byte|MiB" r.err || fail "road table $f: not stopped by the reader: $(cat r.err)"
    printf '{ "name": "m", "bridge": { "model": "modes_table", "file": "%s", "frequencies": [2], "damping_ratio": 0.02, "mass_per_length": 1e4 }, "vehicles": [ { "model": "force", "mass": 1000, "position": 0, "speed": 20 } ] }' "$f" >mt.json
    refuse "modes table" $f "$MLPV" simulate mt.json -q
    grep -Eq "NUL byte|MiB" r.err || fail "modes table $f: not stopped by the reader: $(cat r.err)"
    printf '{ "name": "c", "bridge": { "model": "complex_modes", "file": "%s" }, "vehicles": [ { "model": "force", "mass": 1000, "position": 0, "speed": 20 } ] }' "$f" >cm.json
    refuse "complex modes" $f "$MLPV" simulate cm.json -q
    grep -Eq "NUL byte|MiB" r.err || fail "complex modes $f: not stopped by the reader: $(cat r.err)"
done
printf 'SECRET-LINE my private notes\nmore\n' >notes.txt
"$MLPV" simulate notes.txt -q 2>n.err
[ $? -eq 2 ] || fail "a text file as scenario is not exit 2"
grep -q SECRET n.err && fail "the message quotes the file: $(cat n.err)"
grep -q 'not a JSON scenario' n.err || fail "the message does not say what it is: $(cat n.err)"
ok "a text file is not quoted: $(cat n.err)"
for m in modes_table complex_modes; do
    printf '{ "name": "m", "bridge": { "model": "%s", "file": "notes.txt" }, "vehicles": [ { "model": "force", "mass": 1000, "position": 0, "speed": 20 } ] }' $m >t.json
    [ $m = modes_table ] && sed -i 's/"file": "notes.txt"/& , "frequencies": [2], "damping_ratio": 0.02, "mass_per_length": 1e4/' t.json
    "$MLPV" simulate t.json -q 2>t.err
    [ $? -eq 2 ] || fail "$m: a text file as table is not exit 2: $(cat t.err)"
    grep -q SECRET t.err && fail "$m: the message quotes the file: $(cat t.err)"
    grep -q 'notes.txt:1' t.err || fail "$m: the message does not name the file and line: $(cat t.err)"
    printf 'x,phi1\n0,SECRET\n' >cells.csv # a header, then a cell that is no number
    sed 's/notes.txt/cells.csv/' t.json >t2.json
    "$MLPV" simulate t2.json -q 2>t2.err
    [ $m = complex_modes ] || { grep -q SECRET t2.err && fail "$m: a data cell is quoted: $(cat t2.err)"; }
done
ok "a text file as a table is not quoted"
finish
