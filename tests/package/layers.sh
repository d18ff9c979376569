#!/usr/bin/env bash
# The one-way rule of docs/architecture.md, checked on the built objects: no object of a
# layer references a symbol defined in a later one. Folders, lowest first; within lpv and
# synth the folders are ordered too (norms < lmi < form < sweep < stream < cert < grid < io).
# Models (bridge, vehicle, road) must not call each other either.
# Every public header above base carries a guard: compiled in a lower layer it is an error.
# Usage: bash layers.sh BUILD_DIR SOURCE_DIR
set -u
build=$1
src=${2:-}
order=(src/base src/bridge src/vehicle src/road src/plant src/sim src/io
    lpv/norms lpv/lmi lpv/form lpv/sweep lpv/stream lpv/cert lpv/grid lpv/io
    synth synth/law synth/tune synth/lpvsyn synth/io src/scenario src/sweep src/sweep/io)
declare -A rank
for i in "${!order[@]}"; do rank[${order[$i]}]=$i; done
siblings=" src/bridge src/vehicle src/road " # same layer, no calls between them

folder_of() { # CMakeFiles/mlpv_X.dir/<folder>/<file>.c.o -> <folder>
    local p=${1#*.dir/}
    dirname "$p"
}
mapfile -t objs < <(find "$build/CMakeFiles" -path '*/mlpv_*.dir/*' -name '*.c.o' | grep -v '/mlpv_cli.dir/' | sort)
if [ ${#objs[@]} -lt 50 ]; then
    echo "FAIL: only ${#objs[@]} library objects under $build/CMakeFiles (is this the build folder?)"
    exit 1
fi
declare -A def where
for o in "${objs[@]}"; do
    f=$(folder_of "$o")
    if [ -z "${rank[$f]:-}" ]; then
        echo "FAIL: $o is in folder $f, which has no place in the layer order"
        exit 1
    fi
    where[$o]=$f
    while read -r s; do def[$s]=$o; done < <(nm -g --defined-only "$o" | awk '$2 ~ /^[TDRB]$/ {print $3}')
done
bad=0 edges=0
for o in "${objs[@]}"; do
    fa=${where[$o]}
    while read -r s; do
        d=${def[$s]:-}
        [ -z "$d" ] && continue
        fb=${where[$d]}
        [ "$fa" = "$fb" ] && continue
        edges=$((edges + 1))
        if [ "${rank[$fb]}" -gt "${rank[$fa]}" ]; then
            echo "upward: ${o#*.dir/} ($fa) calls $s of ${d#*.dir/} ($fb)"
            bad=1
        elif [[ $siblings == *" $fa "* && $siblings == *" $fb "* ]]; then
            echo "sideways: ${o#*.dir/} ($fa) calls $s of ${d#*.dir/} ($fb)"
            bad=1
        fi
    done < <(nm -u "$o" | awk '{print $2}')
done
echo "${#objs[@]} objects, $edges calls between folders"
if [ -n "$src" ] && command -v cc >/dev/null; then
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    nguard=0
    for h in "$src"/include/mlpv/*.h; do
        name=$(basename "$h")
        L=$(grep -o 'MLPV_LAYER < MLPV_LAYER_[A-Z]*' "$h" | head -n 1 | sed 's/.*MLPV_LAYER_//')
        if [ -z "$L" ]; then
            case $name in status.h | matrix.h | ss.h | api.h) continue ;; esac
            echo "FAIL: $name has no layer guard"
            bad=1
            continue
        fi
        printf '#include "mlpv/%s"\nint main(void) { return 0; }\n' "$name" >"$tmp/t.c"
        for d in "-DMLPV_LAYER=1 -DMLPV_LAYER_$L=1" "-DMLPV_LAYER=0 -DMLPV_LAYER_$L=1"; do
            # shellcheck disable=SC2086
            cc -std=c11 -fsyntax-only $d -I"$src/include" -I"$build/include" "$tmp/t.c" 2>/dev/null
            rc=$?
            case "$d" in
            *LAYER=1*) [ $rc -eq 0 ] || { echo "FAIL: $name does not compile in its own layer"; bad=1; } ;;
            *) [ $rc -ne 0 ] || { echo "FAIL: $name compiles in a lower layer"; bad=1; } ;;
            esac
        done
        nguard=$((nguard + 1))
    done
    echo "$nguard public headers refuse a lower layer"
    # the public API speaks only mlpv: no stdio, no third-party type, no internal name
    for h in "$src"/include/mlpv/*.h; do
        code=$(perl -0pe 's{/\*.*?\*/}{}gs' "$h")
        leak=$(printf '%s\n' "$code" | grep -nE 'stdio\.h|FILE \*|cJSON|nlopt_opt|nlopt_algorithm|N_Vector|SUNMatrix|sunrealtype|mat_t|matvar|\bmlpv__' | head -n 3)
        [ -z "$leak" ] || { echo "FAIL: $(basename "$h") exposes: $leak"; bad=1; }
    done
fi
[ $bad -eq 0 ] && echo "all calls go down the layers" || echo "FAIL: the layers are broken"
exit $bad
