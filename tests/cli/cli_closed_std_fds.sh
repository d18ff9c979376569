#!/usr/bin/env bash
# mlpv simulate started with its standard streams closed (a daemon, `<&- >&-`): gnuplot's
# pipe and session socket may then be file descriptors 0..2, which the child's dup2 onto
# themselves would leave close-on-exec; the PNGs must still be drawn, the same bytes as
# with the streams open.
# Usage: bash cli_closed_std_fds.sh MLPV_BINARY SOURCE_DIR
set -u
MLPV=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
command -v gnuplot >/dev/null 2>&1 || { echo "SKIP: no gnuplot"; exit 0; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

"$MLPV" simulate "$SRC/examples/half_car.json" -o "$TMP/open" -q || fail "open streams: exit $?"
"$MLPV" simulate "$SRC/examples/half_car.json" -o "$TMP/in" -q <&- || fail "stdin closed: exit $?"
"$MLPV" simulate "$SRC/examples/half_car.json" -o "$TMP/out" -q >&- 2>"$TMP/err" || fail "stdout closed: exit $?"
"$MLPV" simulate "$SRC/examples/half_car.json" -o "$TMP/all" -q <&- >&- 2>&- || fail "all closed: exit $?"
for d in in out all; do
    for png in simulate.png positions.png; do
        cmp -s "$TMP/open/$png" "$TMP/$d/$png" || fail "$d: $png missing or not the same as with the streams open"
    done
done
[ ! -s "$TMP/err" ] || fail "stdout closed: messages $(cat "$TMP/err")"
[ "$fails" -eq 0 ] && echo "PASS: PNGs drawn with standard streams closed"
exit "$fails"
