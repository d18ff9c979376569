#!/usr/bin/env bash
# mlpv export --schedule must not copy keys or values of its input into C, JSON or CSV:
# a key that closes a C comment and defines a function, a key with '"' or ',', a value
# of 1e400 (inf), a parameter the tuned controller does not have: each is exit 2 with the
# reason and writes no file. A good schedule compiles, and its header defines no other
# function than the evaluation.
# Usage: bash schedule_injection.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/common.sh" "$@"
scenario "sched" >s.json
"$MLPV" tune s.json -o T -q || { fail "tune exited $?"; finish; }
grep -q '"c_sky@20"' T/tune.json || fail "tune.json has no c_sky@20 (the cases below edit it)"

# edit FILE FROM TO OUT: replace the first literal FROM by TO (sed-free: keys hold / and *)
edit() { awk -v f="$2" -v t="$3" 'BEGIN{done=0} { if (!done) { i = index($0, f);
    if (i) { $0 = substr($0, 1, i - 1) t substr($0, i + length(f)); done = 1 } } print }' "$1" >"$4"; }

edit T/tune.json '"c_sky@20":' '"k */ int mlpv_injected(void){return 42;} /*":' inj_comment.json
edit T/tune.json '"c_sky@20":' '"a\"b,c":' inj_quote.json
edit T/tune.json '"c_sky@20":' '"c_sky\ninjected":' inj_newline.json
awk '{ sub(/"c_sky@20":[^,]*/, "\"c_sky@20\": 1e400"); print }' T/tune.json >inj_inf.json
edit T/tuned.json '"parameters":' '"parameters": { "c_skyx": 1 }, "x":' inj_unknown.json
grep -q 1e400 inj_inf.json || fail "the 1e400 case was not made"
for c in comment quote newline inf unknown; do
    for ext in h json csv; do
        rm -f out.$ext
        "$MLPV" export inj_$c.json --schedule out.$ext >$c.out 2>$c.err
        rc=$?
        [ $rc -eq 2 ] || fail "$c .$ext: exit $rc, expected 2 ($(cat $c.err))"
        [ -e out.$ext ] && fail "$c .$ext: a file was written"
        grep -q '^mlpv: ' $c.err || fail "$c .$ext: no message"
    done
    ok "$c: refused ($(head -n 1 $c.err))"
done

# the good schedule: its header links beside a program's own functions
"$MLPV" export T/tune.json --schedule good.h -q || fail "good export exited $?"
"$MLPV" export T/tuned.json --schedule good2.h -q || fail "good export of tuned.json exited $?"
cmp -s good.h good2.h || fail "tune.json and tuned.json give different headers"
if command -v cc >/dev/null; then
    printf '#include "good.h"\nint main(void) { double g[8]; %s(5.0, g); return !(g[0] >= 0); }\n' \
        "$(grep -o '[A-Za-z_0-9]*schedule_eval' good.h | head -n 1)" >main.c
    cc -std=c11 -Wall -Werror -c main.c -o main.o || fail "the good header does not compile"
    nfun=$(nm main.o | awk '$2 == "T"' | wc -l)
    [ "$nfun" -eq 2 ] || fail "the header defines $((nfun - 1)) functions, expected 1: $(nm main.o)"
    ok "good header compiles with one function"
fi
finish
