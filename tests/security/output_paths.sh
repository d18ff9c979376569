#!/usr/bin/env bash
# Output paths: a -o that does not fit is refused before any work (a truncated path would
# overwrite another folder's results); so are -o on a file and a read-only folder; scenario
# names that would make hidden or odd folders (., .., ..., .x) or carry control characters
# are exit 2; a control byte in a message never reaches the terminal raw.
# Usage: bash output_paths.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/common.sh" "$@"
scenario "paths" >s.json

# 1010 slashes then a folder: the old code cut it at 1024 bytes and wrote elsewhere
long=$(printf '/%.0s' $(seq 1010))$TMP/victim/deep
mkdir -p victim
"$MLPV" simulate s.json -o "$long" -q 2>long.err
rc=$?
[ $rc -eq 2 ] || fail "long -o: exit $rc, expected 2"
grep -q 'too long' long.err || fail "long -o: message $(cat long.err)"
[ -z "$(ls -A victim)" ] || fail "long -o: wrote into victim/: $(ls -A victim)"
# a path as long as allowed still works (the limit is not off by a lot)
mid=$TMP/$(printf 'd%.0s' $(seq 200))/$(printf 'e%.0s' $(seq 200))
"$MLPV" simulate s.json -o "$mid" -q || fail "a 400-byte -o was refused"
[ -s "$mid/simulate.csv" ] || fail "a 400-byte -o wrote no simulate.csv"
ok "long output paths"

touch plainfile
"$MLPV" simulate s.json -o plainfile/sub -q 2>file.err
[ $? -eq 2 ] && grep -q 'not a directory' file.err || fail "-o under a file: $(cat file.err)"
if [ "$(id -u)" -ne 0 ]; then # root writes anywhere: the read-only case needs a user
    mkdir ro && chmod 555 ro
    "$MLPV" simulate s.json -o ro -q 2>ro.err
    [ $? -eq 2 ] && grep -q 'cannot write' ro.err || fail "read-only -o: $(cat ro.err)"
fi
ok "unusable output folders are refused before the work"

for n in . .. ... .hidden; do
    scenario "$n" >"name.json"
    "$MLPV" simulate name.json -q 2>name.err
    rc=$?
    [ $rc -eq 2 ] && grep -q "name: must not start with '.'" name.err || fail "name '$n': exit $rc, $(cat name.err)"
done
[ ! -e out ] || [ -z "$(ls -A out)" ] || fail "a refused name made a folder: $(ls -A out)"
scenario 'red\u001b[31m' >ctl.json
"$MLPV" simulate ctl.json -q 2>ctl.err
[ $? -eq 2 ] && grep -q 'control characters' ctl.err || fail "control name: $(cat ctl.err)"
printf '{ "name": "k", "evil\\u001b[2Jkey": 1 }' >key.json
"$MLPV" simulate key.json -q 2>key.err
[ $? -eq 2 ] || fail "a bad key is not exit 2"
if LC_ALL=C grep -q "$(printf '\033')" ctl.err key.err; then fail "an escape byte reached stderr"; fi
grep -q 'evil\\x1b\[2Jkey' key.err || fail "the key is not shown escaped: $(cat key.err)"
# C1 controls (U+009B is a CSI on some terminals) are control characters too
scenario "$(printf 'a\302\2332Jb')" >c1.json
"$MLPV" simulate c1.json -q 2>c1.err
[ $? -eq 2 ] && grep -q 'control characters' c1.err || fail "C1 name: $(cat c1.err)"
# without a "name", the file name is the name: the same rules, by replacing
scenario "x" | grep -v '"name"' | sed '1s/^/{ /' >noname.json
sed -i '2s/^  "bridge"/  "bridge"/' noname.json
if "$MLPV" simulate noname.json -o nn -q; then
    cp noname.json "$(printf '\033[31mRED')".json
    cp noname.json .hid.json
    "$MLPV" simulate "$(printf '\033[31mRED')".json >esc.out 2>esc.err || fail "ESC file name: exit $?"
    if LC_ALL=C grep -q "$(printf '\033')" esc.out esc.err; then fail "the file name's ESC reached the terminal"; fi
    "$MLPV" simulate .hid.json -q || fail ".hid.json: exit $?"
    [ -d out/hid ] && [ ! -e out/.hid ] || fail ".hid.json: $(ls -A out)"
else
    fail "the scenario without a name does not run"
fi
# a channel name: a number right after '@' (strtod would skip a newline)
scenario "chan" | sed 's/"speeds": \[10, 20\]/"speeds": [10], "outputs": ["w@\\n10"]/' >chan.json
grep -q 'w@\\n10' chan.json || fail "the channel case was not made"
"$MLPV" analyze chan.json -q 2>chan.err
[ $? -eq 2 ] || fail "a channel w@<newline>10 is not exit 2: $(cat chan.err)"
ok "names and control characters"
finish
