# Shared by tests/security/*.sh and the tests/cli/*.sh that source it: the binary, a scratch
# folder, fail/ok/finish. Usage inside a script: source "$(dirname "$0")/common.sh" "$@"
set -u
MLPV=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
finish() {
    if [ "$fails" -ne 0 ]; then
        echo "$fails failure(s)"
        exit 1
    fi
    echo "all passed${1:+ $1}"
}
# A small scenario with NAME as its name (NAME: a JSON string body, already escaped).
scenario() {
    cat <<JSON
{ "name": "$1",
  "bridge": { "model": "simply_supported", "length": 20.0, "mass_per_length": 1.0e4,
              "first_frequency": 2.0, "damping_ratio": 0.02, "modes": 3 },
  "vehicles": [ { "model": "quarter_car", "body_mass": 4000, "axle_mass": 500,
      "suspension_stiffness": 3.0e5, "suspension_damping": 1.0e4,
      "tyre_stiffness": 2.0e6, "position": -5.0, "speed": 20.0 } ],
  "road": { "profile": "bump", "at": 4.0, "length": 1.0, "height": 0.02 },
  "simulate": { "points": [10.0], "output_step": 0.01 },
  "analyze": { "grid": { "from": 0, "to": 20, "count": 5 }, "speeds": [10, 20] },
  "tune": { "suspension": { "law": "skyhook", "bounds": { "c_sky": [0, 5.0e4] },
                            "schedule": { "knots": [0, 20] } },
            "objective": { "type": "hinf_max", "inputs": ["road"], "outputs": ["w@10"] },
            "grid": { "from": 0.0, "to": 20.0, "count": 5 }, "max_evals": 4 } }
JSON
}
