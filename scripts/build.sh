#!/usr/bin/env bash
# Builds the FMUs into build/ (build/ContinuumArm.fmu, build/JointPID.fmu) and
# the core library build/lib/libarm_core.so.
#   scripts/build.sh [--no-setup] [extra cmake configure arguments]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$ROOT"
if [[ "${1:-}" == "--no-setup" ]]; then
    shift
else
    bash "$ROOT/scripts/setup.sh"
    source "$ROOT/scripts/env.sh"
fi
cmake -S "$ROOT" -B "$ROOT/build/cmake" -DSUNDIALS_DIR="$SUNDIALS_CONFIG_DIR" \
      -DPython3_EXECUTABLE="$PYTHON" "$@" >/dev/null
cmake --build "$ROOT/build/cmake" -j2
