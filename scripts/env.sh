# Sourced by the scripts: repository root, the Python to use, SUNDIALS paths.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export DEBIAN_FRONTEND=noninteractive
# PYTHON: the venv build/venv if setup made one (the given Python was "externally
# managed"); else $PYTHON if set; else python3 (or python).
if [[ -x "$ROOT/build/venv/bin/python" ]]; then
    PYTHON="$ROOT/build/venv/bin/python"
elif [[ -z "${PYTHON:-}" ]]; then
    if command -v python3 >/dev/null 2>&1; then
        PYTHON="$(command -v python3)"
    elif command -v python >/dev/null 2>&1; then
        PYTHON="$(command -v python)"
    else
        PYTHON=""
    fi
fi
export PYTHON
SUNDIALS_PREFIX="${SUNDIALS_PREFIX:-$ROOT/build/deps/sundials}"
SUNDIALS_CONFIG_DIR="${SUNDIALS_DIR:-$SUNDIALS_PREFIX/lib/cmake/sundials}"
