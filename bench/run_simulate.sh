#!/bin/sh
# Build bench_simulate (Release, warnings as errors) and run it; arguments go to the bench
# (--no-scipy, --quick). BUILD_DIR overrides the build directory.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build-bench}
cmake -S "$root" -B "$build" -DMLPV_WERROR=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target bench_simulate >/dev/null
exec "$build/bench/bench_simulate" "$@"
