#!/usr/bin/env bash
# The one-way rule of docs/architecture.md, checked on the built objects: no object of a
# layer references a symbol defined in a later one. Folders, lowest first; within lpv and
# synth the folders are ordered too (norms < lmi < form < sweep < stream < cert < io).
# Models (bridge, vehicle, road) must not call each other either.
# Usage: bash layers.sh BUILD_DIR
set -u
build=$1
order=(src/base src/bridge src/vehicle src/road src/plant src/sim src/io
    lpv/norms lpv/lmi lpv/form lpv/sweep lpv/stream lpv/cert lpv/io
    synth synth/law synth/tune synth/io src/scenario)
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
[ $bad -eq 0 ] && echo "all calls go down the layers" || echo "FAIL: the layers are broken"
exit $bad
