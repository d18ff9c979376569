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
# marker), for every library the command loads under its soname: those it links and those
# it loads at first use (BLAS, LAPACK, CSDP and what they need), listed by the dynamic
# loader itself (LD_DEBUG=files) during a run that uses them all: an analysis with a
# Lyapunov certificate (eigenvalues, then an SDP).
cat >cert.json <<'JSON'
{ "name": "planted",
  "bridge": { "model": "simply_supported", "length": 20.0, "mass_per_length": 1.0e4,
              "first_frequency": 2.0, "damping_ratio": 0.02, "modes": 2 },
  "vehicles": [ { "model": "sprung_mass", "mass": 4000, "stiffness": 3.0e5, "damping": 1.0e4,
      "position": 0.0, "speed": 20.0 } ],
  "analyze": { "grid": { "from": 0, "to": 20, "count": 3 }, "compute": ["eig", "cqlf"] }
}
JSON
run_all() { "$MLPV" analyze ../cert.json -o out -q; }
if command -v cc >/dev/null; then
    cat >plant.c <<'C'
#include <stdio.h>
__attribute__((constructor)) static void planted(void) {
    FILE *f = fopen("PLANTED_LOADED", "w");
    if (f) fclose(f);
}
C
    rm -rf work && mkdir work
    sonames=$(cd work && LD_DEBUG=files run_all 2>&1 >/dev/null |
              sed -n 's/.*file=\([^ /]*\) \[0\];  \(needed\|dynamically loaded\) by.*/\1/p' |
              grep -v -E '^(libc|libm)\.so' | sort -u)
    [ -s work/out/certificate.json ] || fail "the run that loads every library did not write certificate.json"
    for so in liblapack.so.3 libsdp.so.0; do
        case " $(echo $sonames) " in *" $so "*) ok "$so is among the libraries the run loads" ;;
        *) fail "$so not seen among the loaded libraries: $(echo $sonames)" ;; esac
    done
    # one at a time: a planted library that lacks the real one's symbols stops the loader
    # before later constructors run, so planting all at once would hide the others
    for so in $sonames; do
        rm -rf work && mkdir work
        cc -shared -fPIC -o "work/$so" plant.c 2>/dev/null || { fail "cannot build the planted $so"; continue; }
        (cd work && run_all >/dev/null 2>&1)
        if [ -e work/PLANTED_LOADED ]; then fail "$so planted in the working directory was loaded"; else ok "$so planted in the working directory: not loaded"; fi
    done
else
    echo "note: no C compiler; the planted-library check is skipped"
fi
finish
