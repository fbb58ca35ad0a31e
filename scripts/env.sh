# Sourced by the scripts: repository root, the Python to use, SUNDIALS paths.
# PYTHON: $PYTHON if set; else the venv build/venv if setup made one (on a
# system whose Python is "externally managed"); else python3 (or python).
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export DEBIAN_FRONTEND=noninteractive
if [[ -z "${PYTHON:-}" ]]; then
    if [[ -x "$ROOT/build/venv/bin/python" ]]; then
        PYTHON="$ROOT/build/venv/bin/python"
    elif command -v python3 >/dev/null 2>&1; then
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
