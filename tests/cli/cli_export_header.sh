#!/usr/bin/env bash
# mlpv export CONTROLLER --header [FILE] [--prefix NAME]: the header that mlpv synthesize wrote,
# again from controller.json, the same bytes for the same prefix (default and --prefix, an LPV
# file and a scenario source), the
# default FILE beside the controller; and bad input exits 2 with a message naming what and
# where, writing nothing.
# Usage: bash cli_export_header.sh MLPV_BINARY SOURCE_DIR
source "$(dirname "$0")/../security/common.sh" "$@"
plant=$SRC/tests/cli/data/lpv_small_plant.json
"$MLPV" synthesize "$plant" -o syn -q || fail "synthesize exited $?"
"$MLPV" synthesize "$plant" -o synp --prefix span_b -q || fail "synthesize --prefix exited $?"
"$MLPV" export syn/controller.json --header again.h -q || fail "export --header exited $?"
cmp -s syn/controller.h again.h && ok "default prefix: the same bytes" || fail "again.h differs from controller.h"
"$MLPV" export synp/controller.json --header again_b.h --prefix span_b -q || fail "export --prefix exited $?"
cmp -s synp/controller.h again_b.h && ok "--prefix span_b: the same bytes" || fail "again_b.h differs"
grep -q '^void span_b_eval(' again_b.h || fail "span_b_eval not defined"
# a scenario source takes --prefix too (its synthesize section names the plant)
"$MLPV" synthesize "$SRC/examples/synthesize_paper_hard.json" -o scn --prefix paper_hard -q ||
    fail "synthesize SCENARIO --prefix exited $?"
grep -q '^void paper_hard_eval(' scn/controller.h || fail "scenario: paper_hard_eval not defined"
"$MLPV" export scn/controller.json --header scn_again.h --prefix paper_hard -q || fail "export (scenario) exited $?"
cmp -s scn/controller.h scn_again.h && ok "scenario source: the same bytes" || fail "scn_again.h differs"
mkdir beside && cp syn/controller.json beside/ && "$MLPV" export beside/controller.json --header -q ||
    fail "export --header without FILE exited $?"
cmp -s syn/controller.h beside/controller.h && ok "no FILE: controller.h beside the controller" ||
    fail "beside/controller.h missing or different"

# bad input: exit 2, the message names the file and what is wrong, nothing written
expect_bad() { # FILE MESSAGE-PART [FLAGS..]
    local f=$1 want=$2
    shift 2
    rm -f out.h
    "$MLPV" export "$f" --header out.h "$@" 2>err.txt
    local rc=$?
    [ $rc -eq 2 ] || fail "$f $*: exit $rc (expected 2)"
    grep -qF -- "$want" err.txt || fail "$f $*: message '$(cat err.txt)' lacks '$want'"
    [ -e out.h ] && fail "$f $*: out.h written"
    ls -a | grep -q '^\.out\.h\.tmp' && fail "$f $*: a temporary is left"
    return 0
}
expect_bad "$plant" 'not a controller'
python3 - <<'PY' || fail "python3 could not write the bad files"
import json
c = json.load(open("syn/controller.json"))
def put(name, f):
    d = json.loads(json.dumps(c)); f(d); json.dump(d, open(name, "w"))
put("nan.json", lambda d: d["B"][0][1].__setitem__(0, None))
put("size.json", lambda d: d["A"][0].pop())
put("cols.json", lambda d: d["C"][0][0].append(1.0))
put("points.json", lambda d: d["D"].append(d["D"][0]))
put("names.json", lambda d: d.__setitem__("inputs", 7))
put("order.json", lambda d: d["parameters"][0].__setitem__("values", [1.0, 1.0]))
put("kind.json", lambda d: d.__setitem__("kind", "plant"))
d = json.loads(json.dumps(c)); d["D"][0][0][0] = "HUGE"
open("huge.json", "w").write(json.dumps(d).replace('"HUGE"', '1e999'))
PY
expect_bad nan.json 'B at point 1 (rho = 0.5), entry (2, 1) is not a finite number'
expect_bad size.json 'A at point 1 (rho = 0.5) must have 2 rows'
expect_bad cols.json 'C at point 1 (rho = 0.5), row 1 must have 2 entries'
expect_bad points.json '"D" must be an array of 1 entries'
expect_bad names.json '"inputs" must be an array'
expect_bad order.json 'parameters[0].values[1] is not above'
expect_bad kind.json 'not a controller'
expect_bad huge.json 'D at point 1 (rho = 0.5), entry (1, 1) is not a finite number'
printf '{"format": "mlpv-lpv", "format_version": 2, "kind": "controller"' >trunc.json
expect_bad trunc.json 'not valid JSON'
expect_bad missing.json 'missing.json'
expect_bad syn/controller.json "--prefix 'Bad'" --prefix Bad
"$MLPV" export syn/controller.json --header out.txt 2>err.txt
[ $? -eq 2 ] && grep -qF 'ending in .h' err.txt || fail "--header out.txt: $(cat err.txt)"
"$MLPV" export syn/controller.json --header a.h b.h 2>/dev/null
[ $? -eq 2 ] || fail "two header files accepted"
"$MLPV" export syn/controller.json --schedule x.h --prefix k 2>err.txt
[ $? -eq 2 ] && grep -qF -- '--prefix is for --header' err.txt || fail "--prefix without --header: $(cat err.txt)"
finish
