#!/usr/bin/env bash
# mlpv synthesize writes controller.h from a file whose names are hostile: a parameter name
# that closes a C comment and defines a function, channel names with "*/", a preprocessor
# line and a trigraph. The header must compile, define lpvctrl_eval and nothing else, and
# contain none of those strings (names reach it only through the comment filter). The prefix
# of the header's names (--prefix) is the one input that reaches code: hostile ones (code,
# a comment or a directive in it, upper case that would clash, reserved names) exit 2
# naming --prefix and write nothing, for synthesize and for export --header.
# Usage: bash controller_header_injection.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/common.sh" "$@"
cat >hostile.json <<'JSON'
{"format": "mlpv-lpv", "format_version": 2,
 "parameters": [{"name": "*/int injected(){return 1;}/*", "values": [0.5]}],
 "states": ["*/int injected_x=2;/*", "x2 ??/"],
 "inputs": ["w1", "*/ #define lpvctrl_eval inj /*", "*/int injected_u;/*"],
 "outputs": ["z1", "z2", "#include </etc/passwd>"],
 "A": [[[0, 1], [-1.5, -0.2]]],
 "B": [[[0, 0, 0], [1, 0, 1]]],
 "C": [[[1, 0], [0, 0], [1, 0]]],
 "D": [[[0, 0, 0], [0, 0, 1], [0, 1, 0]]],
 "partition": {"disturbances": 2, "controls": 1, "performance": 2, "measurements": 1}}
JSON
cp hostile.json '*; touch pwned; #.json'
"$MLPV" synthesize '*; touch pwned; #.json' -o out -q || fail "synthesize exited $?"
[ -e pwned ] && fail "a shell command in the file name ran"
[ -s out/controller.h ] || { fail "no controller.h"; finish; }
for bad in 'injected()' 'int injected' '=2;' '#define lpvctrl_eval' '#include' '??/' 'touch pwned'; do
    grep -qF "$bad" out/controller.h && fail "controller.h contains '$bad'"
done
[ "$(grep -c '\*/' out/controller.h)" -eq "$(grep -c '/\*' out/controller.h)" ] ||
    fail "comment delimiters do not pair up"
if command -v cc >/dev/null; then
    printf '#include "out/controller.h"\nint main(void) { double rho[1] = {0.5}, D[1]; lpvctrl_eval(rho, 0, 0, 0, 0, D); return !(D[0] == D[0]); }\n' >main.c
    cc -std=c11 -Wall -Wextra -pedantic -Werror -c main.c -o main.o || fail "the header does not compile"
    nm main.o | grep -qi injected && fail "an injected symbol is defined: $(nm main.o)"
    funs=$(nm main.o | awk '$2 == "T" {print $3}' | sort | tr '\n' ' ')
    [ "$funs" = "lpvctrl_eval main " ] || fail "functions defined: '$funs' (expected lpvctrl_eval main)"
    cc main.o -o main && ./main || fail "the program does not run"
    ok "controller.h compiles; defined: $funs"
fi
for p in 'x(){return 1;}int y' 'a*/b' 'k
#define lpvctrl_eval inj' 'Beam' 'a b' '__k' 'mlpv' 'is_k' '../k' "\$(touch pwned)"; do
    rm -rf bad
    "$MLPV" synthesize hostile.json -o bad --prefix "$p" -q 2>err.txt
    rc=$?
    [ $rc -eq 2 ] || fail "synthesize --prefix '$p' exited $rc (expected 2)"
    grep -qF -- '--prefix' err.txt || fail "synthesize --prefix '$p': message '$(cat err.txt)' does not name --prefix"
    [ -e bad ] && fail "synthesize --prefix '$p' wrote $(ls bad)"
    "$MLPV" export out/controller.json --header bad.h --prefix "$p" -q 2>err.txt
    rc=$?
    [ $rc -eq 2 ] && grep -qF -- '--prefix' err.txt || fail "export --prefix '$p': exit $rc, '$(cat err.txt)'"
    [ -e bad.h ] && fail "export --prefix '$p' wrote bad.h"
done
[ -e pwned ] && fail "a shell command in a prefix ran"
ok "hostile prefixes refused"
finish
