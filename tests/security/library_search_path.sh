#!/bin/bash
# The command and libmlpv.so must not look for shared libraries in the current directory.
# CMake pads the build-tree RUNPATH of installed targets with a trailing ':' (room for the
# rewrite at install), and the dynamic loader reads an empty RUNPATH element as '.', so a
# libcjson.so.1 left in a shared results folder ran inside `mlpv` started from there.
# Usage: library_search_path.sh MLPV SOURCE_DIR
source "$(dirname "$0")/common.sh" "$@"
LIBDIR=$(dirname "$MLPV")

# 1. No empty or relative element in the RUNPATH/RPATH of the command and the shared library.
for f in "$MLPV" "$LIBDIR"/libmlpv.so.*; do
    [ -e "$f" ] || continue
    paths=$(readelf -d "$f" | sed -n 's/.*(R\(UN\)\{0,1\}PATH).*\[\(.*\)\]/\2/p')
    bad=0
    if [ -n "$paths" ]; then
        IFS=: read -r -a parts <<<"$paths"
        [[ "$paths" == *: || "$paths" == :* || "$paths" == *::* ]] && bad=1
        for p in "${parts[@]}"; do
            case "$p" in /*|'$ORIGIN'*) ;; *) bad=1 ;; esac
        done
    fi
    if [ "$bad" -eq 0 ]; then ok "$(basename "$f"): search path '${paths}'"; else fail "$(basename "$f"): search path '${paths}' has an empty or relative element"; fi
done

# 2. A planted library in the working directory is not loaded (its constructor would leave a
# marker), for every library the command needs, under its soname.
if command -v cc >/dev/null; then
    cat >plant.c <<'C'
#include <stdio.h>
__attribute__((constructor)) static void planted(void) {
    FILE *f = fopen("PLANTED_LOADED", "w");
    if (f) fclose(f);
}
C
    sonames=$(readelf -d "$MLPV" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | grep -v -E '^(libc|libm)\.so')
    # one at a time: a planted library that lacks the real one's symbols stops the loader
    # before later constructors run, so planting all at once would hide the others
    for so in $sonames; do
        rm -rf work && mkdir work
        cc -shared -fPIC -o "work/$so" plant.c 2>/dev/null || { fail "cannot build the planted $so"; continue; }
        (cd work && "$MLPV" --version >/dev/null 2>&1)
        if [ -e work/PLANTED_LOADED ]; then fail "$so planted in the working directory was loaded"; else ok "$so planted in the working directory: not loaded"; fi
    done
else
    echo "note: no C compiler; the planted-library check is skipped"
fi
finish
