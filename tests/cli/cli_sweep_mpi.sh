#!/usr/bin/env bash
# mlpv sweep under mpirun (SPEC "Parametric studies"; registered only when mlpv is built
# with MPI and mpirun exists): two ranks write the same sweep.csv, byte for byte, as one
# process on two threads, and the same sweep.json but for seconds, threads and ranks; a
# rank killed in the middle of a sweep ends the job (no hang), the journal keeps the rows
# rank 0 received, and --resume under mpirun finishes it identically.
# Usage: bash cli_sweep_mpi.sh MLPV SOURCE_DIR MPIRUN
set -u
MLPV=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
MPIRUN=${3:-mpirun}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# A root CI container without ssh: the local launcher only (plm isolated), root allowed,
# more ranks than cores allowed, no single-copy transfers between ranks (CMA needs ptrace,
# which containers often forbid). Open MPI's own allocations are not ours to leak-check.
export OMPI_MCA_plm=isolated OMPI_MCA_btl_vader_single_copy_mechanism=none
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
if [ -n "${ASAN_OPTIONS:-}" ]; then
    export ASAN_OPTIONS="${ASAN_OPTIONS//detect_leaks=1/detect_leaks=0}"
fi
mpi() { timeout 120 "$MPIRUN" --allow-run-as-root --oversubscribe -n 2 "$@"; }

if ! mpi true >mpi.log 2>&1; then
    echo "SKIP: mpirun cannot start two ranks here: $(head -n 5 mpi.log)"
    exit 77
fi

# 24 cases of unequal cost (the slow crossings take longest): a speed axis and two draws
cat >s.json <<'JSON'
{ "name": "mpi-sweep",
  "bridge": { "model": "simply_supported", "length": 20.0, "mass_per_length": 1.0e4,
              "first_frequency": 2.0, "damping_ratio": 0.05, "modes": 3 },
  "vehicles": [ { "model": "sprung_mass", "mass": 3.0e4, "frequency": 15.0,
                  "damping_ratio": 0.10, "position": 0.0, "speed": 30.0 } ],
  "platoon": { "count": 3, "spacing": 15.0 },
  "road": { "profile": "smooth" },
  "contact": "bilateral",
  "simulate": { "output_step": 0.002, "points": [5.0, 10.0] },
  "sweep": { "task": "simulate",
             "axes": [ { "key": "vehicles[0].speed", "from": 5, "to": 40, "count": 12 } ],
             "monte_carlo": { "count": 2, "seed": 7,
                              "vary": [ { "key": "vehicles[0].mass", "uniform": [2.5e4, 3.5e4] } ] } } }
JSON
# sweep.json without the keys of the run
norun() { grep -Ev '^	"(seconds|threads|ranks)":	' "$1"; }
same_files() { # DIR_A DIR_B WHAT
    cmp -s "$1/sweep.csv" "$2/sweep.csv" || fail "$3: sweep.csv differs from the threaded run's"
    cmp -s <(norun "$1/sweep.json") <(norun "$2/sweep.json") ||
        fail "$3: sweep.json differs beyond seconds, threads and ranks: $(diff <(norun "$1/sweep.json") <(norun "$2/sweep.json") | head -n 6)"
}

"$MLPV" sweep s.json -o T --threads 2 -q || fail "threaded sweep exited $?"
mpi "$MLPV" sweep s.json -o M --threads 1 >m.out 2>m.err
rc=$?
[ $rc -eq 0 ] || fail "mpirun -n 2 mlpv sweep exited $rc: $(head -n 5 m.err)"
same_files T M "2 ranks"
grep -q '"ranks":	2' M/sweep.json || fail "sweep.json does not say ranks 2"
[ "$(grep -c 'cases (24 ok, 0 failed)' m.out)" = 1 ] || fail "not one summary line (rank 0's): $(cat m.out)"
[ ! -e M/sweep.journal ] || fail "the journal is left after a complete run"
echo "ok: 2 ranks write the threaded run's files ($(head -n 1 m.out))"

# a bad case, from standard input (it reaches rank 0 only, which passes the text to every
# rank): exit 2 on every rank, one message (rank 0's)
sed 's/"uniform": \[2.5e4, 3.5e4\]/"uniform": [-2.5e4, 3.5e4]/' s.json >bad.json
mpi "$MLPV" sweep - -o B --threads 1 <bad.json >/dev/null 2>b.err
rc=$?
[ $rc -eq 2 ] || fail "a bad case under mpirun exited $rc, expected 2"
[ "$(grep -c '^mlpv: .*must be > 0' b.err)" = 1 ] || fail "not one message for a bad case: $(cat b.err)"
# an unfinished journal (rank 0's alone to see): every rank stops, exit 2
mkdir -p J && printf 'junk\n' >J/sweep.journal
mpi "$MLPV" sweep s.json -o J --threads 1 >/dev/null 2>j.err
rc=$?
[ $rc -eq 2 ] || fail "an existing journal under mpirun exited $rc, expected 2"

# A rank that dies: rank 1 is frozen (SIGSTOP) once rank 0 has journaled a row, so rank 0
# computes every other case, then killed (SIGKILL): mpirun ends the job (rank 0 does not
# wait forever), the journal holds every case but rank 1's one in flight, and --resume
# under mpirun finishes the sweep with the threaded run's sweep.csv (48 costlier cases).
sets=(--set bridge.modes=10 --set sweep.monte_carlo.count=4)
"$MLPV" sweep s.json "${sets[@]}" -o KT --threads 2 -q || fail "threaded sweep (48 cases) exited $?"
mpi "$MLPV" sweep s.json "${sets[@]}" -o K --threads 1 -q >k.out 2>&1 &
job=$!
rows() { if [ -f K/sweep.journal ]; then echo $(($(wc -l <K/sweep.journal) - 2)); else echo 0; fi; }
rank1() { # this test's rank 1: its folder and its rank
    local p
    for p in $(pgrep -x mlpv); do
        [ "$(readlink "/proc/$p/cwd" 2>/dev/null)" = "$(pwd -P)" ] || continue
        tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1' && echo "$p"
    done
}
r1="" last=-1 still=0 stopped=0
for _ in $(seq 1 3000); do # at most 60 s
    kill -0 "$job" 2>/dev/null || break
    [ -n "$r1" ] || r1=$(rank1)
    n=$(rows)
    if [ $stopped = 0 ]; then
        [ -n "$r1" ] && [ "$n" -ge 1 ] && kill -STOP "$r1" && stopped=1
    else # rank 0 alone now: until it has done what it can
        if [ "$n" = "$last" ]; then still=$((still + 1)); else still=0 last=$n; fi
        [ "$n" -ge 47 ] || [ $still -ge 150 ] && break
    fi
    sleep 0.02
done
[ $stopped = 1 ] && kill -KILL "$r1"
wait "$job"
rc=$?
n=$(rows)
if [ $stopped = 1 ] && [ -f K/sweep.journal ]; then
    [ $rc -ne 0 ] || fail "mpirun exited 0 after rank 1 was killed"
    [ "$n" -ge 47 ] || fail "the journal has $n of 48 rows after rank 1 died, expected all but its case in flight"
    echo "ok: rank 1 killed, mpirun exited $rc, the journal kept $n of 48 rows"
    mpi "$MLPV" sweep s.json "${sets[@]}" -o K --threads 1 --resume >r.out 2>r.err
    rc=$?
    [ $rc -eq 0 ] || fail "mpirun mlpv sweep --resume exited $rc: $(head -n 5 r.err)"
    grep -q "read back from the journal" r.out || fail "--resume read nothing back: $(cat r.out)"
    cmp -s KT/sweep.csv K/sweep.csv || fail "killed and resumed: sweep.csv differs from the threaded run's"
    cmp -s <(norun KT/sweep.json | grep -v '^	"resumed":') <(norun K/sweep.json | grep -v '^	"resumed":') ||
        fail "killed and resumed: sweep.json differs beyond seconds, threads, ranks and resumed"
else
    echo "note: the sweep ended (exit $rc) before rank 1 could be stopped; resume not tested"
    [ $rc -eq 0 ] || fail "mpirun sweep (48 cases) exited $rc: $(head -n 5 k.out)"
    same_files KT K "48 cases"
fi

# The rail check (docs/rail.md) under mpirun: the same rail.csv and rail.json (but for
# seconds, threads and ranks) as one process, and only rank 0 writes and prints them
cat >rail.json <<'JSON'
{ "name": "mpi-rail",
  "bridge": { "model": "simply_supported", "length": 15.0, "mass_per_length": 2.0e4,
              "first_frequency": 8.0, "damping_ratio": 0.0135, "modes": 4 },
  "vehicles": [ { "model": "train", "hslm": "A1", "position": 0, "speed": 100 } ],
  "simulate": { "points": [3.75, 7.5, 11.25] },
  "rail": { "trains": ["A9", "A10"], "speeds_kmh": { "from": 380, "to": 400, "step": 10 } } }
JSON
"$MLPV" sweep rail.json -o RT --threads 2 -q --no-plots || fail "threaded rail check exited $?"
mpi "$MLPV" sweep rail.json -o RM --threads 1 --no-plots >rm.out 2>rm.err
rc=$?
[ $rc -eq 0 ] || fail "mpirun -n 2 rail check exited $rc: $(head -n 5 rm.err)"
cmp -s RT/rail.csv RM/rail.csv || fail "rail check: rail.csv differs from the threaded run's"
cmp -s <(norun RT/rail.json) <(norun RM/rail.json) ||
    fail "rail check: rail.json differs beyond seconds, threads and ranks: $(diff <(norun RT/rail.json) <(norun RM/rail.json) | head -n 6)"
[ "$(grep -c 'deck_acceleration: FAILS' rm.out)" = 1 ] || fail "not one verdict line (rank 0's): $(cat rm.out)"
echo "ok: the rail check under 2 ranks writes the threaded run's rail.csv and rail.json"

if [ "$fails" -ne 0 ]; then
    echo "$fails failure(s)"
    exit 1
fi
echo "all passed"
