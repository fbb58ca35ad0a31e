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
# binaries/win64 needs MinGW-w64 (scripts/setup.sh installs it); without it, linux64 only
win64=ON
if ! command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1; then
    win64=OFF
    echo "build: skipped binaries/win64 (no x86_64-w64-mingw32-gcc: apt-get install gcc-mingw-w64-x86-64)" >&2
fi
if ! command -v wine >/dev/null 2>&1; then
    echo "build: no Wine (apt-get install wine64 wine): tests/test_fmu_win64.py will skip its run" >&2
fi
cmake -S "$ROOT" -B "$ROOT/build" -DSUNDIALS_DIR="$SUNDIALS_CONFIG_DIR" \
      ${SUNDIALS_SOURCE:+-DSUNDIALS_SOURCE="$SUNDIALS_SOURCE"} \
      -DPython3_EXECUTABLE="$PYTHON" -DFMU_WIN64=$win64 "$@" >/dev/null
cmake --build "$ROOT/build" -j2
