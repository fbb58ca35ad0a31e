#!/usr/bin/env bash
# Builds tests/rust/fmi_check (the docs/tools.md example with the Rust `fmi` crate, from
# crates.io) and runs it on build/ContinuumArm.fmu; prints "l[1](1 s) = ..." and n_steps.
#   bash scripts/check_rust_fmi.sh [FMU]
# Needs cargo, crates.io and libclang with C headers (the crate's bindgen step): Debian's
# libclang1-14 is enough with GCC's stddef.h on the include path, set here. Takes a few minutes
# the first time (about 160 crates); the build lands in build/rust/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FMU="${1:-$ROOT/build/ContinuumArm.fmu}"
command -v cargo >/dev/null || { echo "check_rust_fmi: no cargo" >&2; exit 2; }
if [[ -z "${LIBCLANG_PATH:-}" ]]; then
    lib=$(bash "$ROOT/scripts/find_libclang.sh") || {
        echo "check_rust_fmi: no libclang (scripts/setup.sh installs libclang1-14 where cargo is)" >&2
        exit 2
    }
    export LIBCLANG_PATH="$lib"
fi
gcc_inc=$(gcc -print-file-name=include 2>/dev/null || true)
if [[ -z "${BINDGEN_EXTRA_CLANG_ARGS:-}" && -f "$gcc_inc/stddef.h" ]]; then
    export BINDGEN_EXTRA_CLANG_ARGS="-I$gcc_inc"
fi
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/build/rust}"
cargo build -q --release --manifest-path "$ROOT/tests/rust/fmi_check/Cargo.toml" >&2
"$CARGO_TARGET_DIR/release/fmi_check" "$FMU"
