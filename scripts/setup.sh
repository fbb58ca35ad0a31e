#!/usr/bin/env bash
# Installs what the project needs on a fresh Debian machine; does nothing that
# is already done (idempotent). Run as root (or with the tools present).
#   - apt: gcc, make, cmake, python3 with pip and venv, dpkg-dev (apt-get source),
#     clang-format (the C style test), libtbb12 (ecospy's native library needs it),
#     ffmpeg (the MP4 of `python -m contarm animate`), chromium (the viewer's browser test),
#     libclang1-14 where cargo is on the machine (the Rust fmi crate's bindgen step, for
#     the docs/tools.md check in tests/test_docs_tools.py)
#   - pip: fmpy numpy scipy matplotlib pytest sympy libcosimpy ecospy hypothesis mypy
#     dask[distributed] pyarrow tqdm wheel rumoca (the Modelica checks), plotly (the viewer
#     embeds its plotly.js), pillow (the GIFs; matplotlib's dependency), and this repository
#     (pip install -e .)
#   - SUNDIALS CVODE (static, PIC) into build/deps/sundials, from Debian's
#     source package (scripts/fetch_sundials.sh), unless SUNDIALS_DIR is given
#   - apt, for the win64 DLLs and their test: gcc-mingw-w64-x86-64 (MinGW-w64) and
#     wine64 + wine (the loader on PATH); where apt-get or root is missing, these are
#     skipped with a message (linux64 builds without them)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$ROOT"

log() { echo "setup: $*" >&2; }

# ---- system packages ----
missing=()
command -v gcc >/dev/null 2>&1 || missing+=(gcc libc6-dev)
command -v make >/dev/null 2>&1 || missing+=(make)
command -v cmake >/dev/null 2>&1 || missing+=(cmake)
command -v dpkg-source >/dev/null 2>&1 || missing+=(dpkg-dev)
command -v xz >/dev/null 2>&1 || missing+=(xz-utils)
command -v clang-format >/dev/null 2>&1 || missing+=(clang-format)
ldconfig -p 2>/dev/null | grep -q 'libtbb\.so\.12 ' || missing+=(libtbb12)
command -v ffmpeg >/dev/null 2>&1 || missing+=(ffmpeg)
command -v chromium >/dev/null 2>&1 || missing+=(chromium)
# libclang, not libclang-cpp (clang-format's dependency): the same probe as check_rust_fmi.sh
if command -v cargo >/dev/null 2>&1 && ! bash "$ROOT/scripts/find_libclang.sh" >/dev/null; then
    missing+=(libclang1-14)
fi
if [[ -z "$PYTHON" ]]; then missing+=(python3 python3-pip python3-venv); fi
if [[ ${#missing[@]} -gt 0 ]]; then
    if ! command -v apt-get >/dev/null 2>&1 || [[ $(id -u) -ne 0 ]]; then
        log "missing ${missing[*]}; install them (needs root and apt-get)"
        exit 1
    fi
    log "apt-get install ${missing[*]}"
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" ca-certificates >&2
    source "$ROOT/scripts/env.sh"
fi

# ---- the win64 cross-compiler and Wine (optional: binaries/win64, tests/test_fmu_win64.py) ----
win_missing=()
command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1 || win_missing+=(gcc-mingw-w64-x86-64)
command -v wine >/dev/null 2>&1 || win_missing+=(wine64 wine)
if [[ ${#win_missing[@]} -gt 0 ]]; then
    if command -v apt-get >/dev/null 2>&1 && [[ $(id -u) -eq 0 ]]; then
        log "apt-get install ${win_missing[*]}"
        [[ ${#missing[@]} -gt 0 ]] || apt-get update -qq
        apt-get install -y -qq --no-install-recommends "${win_missing[@]}" >&2
    else
        log "skipping ${win_missing[*]} (needs root and apt-get): no binaries/win64, its test skips"
    fi
fi

# ---- Python packages ----
externally_managed() {
    "$PYTHON" - <<'PY'
import os, sys, sysconfig
marker = os.path.join(sysconfig.get_paths()["stdlib"], "EXTERNALLY-MANAGED")
sys.exit(0 if os.path.exists(marker) and sys.prefix == sys.base_prefix else 1)
PY
}
if externally_managed; then
    # a system Python that pip may not touch: use a venv in build/venv
    if [[ ! -x "$ROOT/build/venv/bin/python" ]]; then
        log "creating the venv build/venv"
        if ! "$PYTHON" -m venv "$ROOT/build/venv" >/dev/null 2>&1; then
            rm -rf "$ROOT/build/venv"
            log "apt-get install python3-venv"
            apt-get update -qq && apt-get install -y -qq --no-install-recommends python3-venv >&2
            "$PYTHON" -m venv "$ROOT/build/venv"
        fi
    fi
    PYTHON="$ROOT/build/venv/bin/python"
    export PYTHON
fi
if ! "$PYTHON" -m pip --version >/dev/null 2>&1; then
    log "installing pip"
    "$PYTHON" -m ensurepip --upgrade >/dev/null 2>&1 || {
        apt-get update -qq && apt-get install -y -qq --no-install-recommends python3-pip >&2; }
fi
if ! "$PYTHON" -c "import fmpy, numpy, scipy, matplotlib, pytest, sympy, libcosimpy, ecospy, wheel, hypothesis, dask.distributed, pyarrow, tqdm, rumoca, plotly, PIL, mypy" 2>/dev/null; then
    log "pip install fmpy numpy scipy matplotlib pytest sympy libcosimpy ecospy wheel hypothesis dask[distributed] pyarrow tqdm rumoca plotly pillow mypy"
    "$PYTHON" -m pip install -q fmpy numpy scipy matplotlib pytest sympy libcosimpy ecospy wheel hypothesis "dask[distributed]" pyarrow tqdm "rumoca>=0.10.2,<0.11" plotly pillow mypy >&2
fi
here_pkg=$(cd / && "$PYTHON" -c "import contarm, os; print(os.path.dirname(os.path.dirname(os.path.abspath(contarm.__file__))))" 2>/dev/null || true)
if [[ "$here_pkg" != "$ROOT" ]] || ! "$PYTHON" -m pip show contarm >/dev/null 2>&1; then
    log "pip install -e ."
    # offline first (the installed setuptools and wheel), else pip's isolated build
    "$PYTHON" -m pip install -q --no-build-isolation --no-deps -e "$ROOT" >/dev/null 2>&1 ||
        "$PYTHON" -m pip install -q -e "$ROOT" >&2
fi

# ---- SUNDIALS ----
# the source tarball always: the FMUs' sources/ carry CVODE's sources from it (cmake/sundials.cmake)
# (fetch_sundials.sh downloads it once, then prints the one in build/deps/src)
tarball="${SUNDIALS_SOURCE:-$(bash "$ROOT/scripts/fetch_sundials.sh" "$ROOT/build/deps/src")}"
if [[ -n "${SUNDIALS_DIR:-}" ]]; then
    log "using SUNDIALS_DIR=$SUNDIALS_DIR"
elif [[ ! -f "$SUNDIALS_CONFIG_DIR/SUNDIALSConfig.cmake" ]]; then
    log "building CVODE from $tarball"
    cmake -DSUNDIALS_SOURCE="$tarball" -DSUNDIALS_PREFIX="$SUNDIALS_PREFIX" \
          -P "$ROOT/cmake/build_sundials.cmake" >&2
fi
log "ready (python: $PYTHON)"
