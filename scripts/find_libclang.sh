#!/usr/bin/env bash
# Prints the directory of the libclang that bindgen (clang-sys) loads, for LIBCLANG_PATH;
# exits 1 when there is none.
#   bash scripts/find_libclang.sh [ROOT]     (ROOT: a file-system root to search, default /)
# libclang is `libclang.so*` or `libclang-<version>.so*`. `libclang-cpp.so*` (the C++ API,
# which clang-format pulls in) is not it: bindgen cannot use it, so it must not satisfy the
# check that decides whether scripts/setup.sh installs libclang1-14.
set -euo pipefail
root="${1:-}"
shopt -s nullglob
for lib in "$root"/usr/lib/llvm-*/lib/libclang.so* "$root"/usr/lib/llvm-*/lib/libclang-[0-9]*.so* \
           "$root"/usr/lib/*-linux-gnu/libclang.so* "$root"/usr/lib/*-linux-gnu/libclang-[0-9]*.so*; do
    dirname "$lib"
    exit 0
done
exit 1
