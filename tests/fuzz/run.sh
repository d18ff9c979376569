#!/usr/bin/env bash
# Build the libFuzzer harnesses with Debian's clang (build-fuzz/) and run each for SECONDS
# over its seed corpus (tests/fuzz/corpus/<target>, read only; new inputs go to a temporary
# folder). A crash, a leak, a hang (10 s) or 2 GB of memory fails the run; the input that
# did it is kept in build-fuzz/artifacts/. Usage: bash tests/fuzz/run.sh [SECONDS]
set -euo pipefail
seconds=${1:-60}
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$src/build-fuzz
command -v clang >/dev/null || { echo "fuzz: clang is not installed (apt-get install clang)"; exit 1; }
# without MPI: no harness uses it (and the build checks that mlpv builds without it)
cmake -S "$src" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Debug -DMLPV_FUZZ=ON -DMLPV_MPI=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" >/dev/null
mkdir -p "$build/artifacts"
for t in scenario csv set lpv_file; do
    work=$(mktemp -d)
    echo "fuzz_$t: $seconds s"
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
        "$build/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$build/artifacts/fuzz_$t-" \
        "$work" "$src/tests/fuzz/corpus/$t" >"$build/fuzz_$t.log" 2>&1 || {
        tail -n 40 "$build/fuzz_$t.log"
        rm -rf "$work"
        echo "fuzz_$t: FAILED (input in $build/artifacts/)"
        exit 1
    }
    grep -E '^stat::number_of_executed_units' "$build/fuzz_$t.log" || true
    rm -rf "$work"
done
echo "fuzz: all harnesses ran clean"
