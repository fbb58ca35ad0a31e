"""Every hand-written C file follows .clang-format (one C style for the whole tree).

The generated fmu_src/arm/planar_slice.c and chain_slice.c are exempt: their bytes are what
scripts/gen_planar_slice.py and gen_chain_slice.py write (tests/test_core_generated.py). clang-format is
installed by scripts/setup.sh; a missing one is a failure, not a skip, so CI cannot
pass without checking.
"""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GENERATED = {"fmu_src/arm/planar_slice.c", "fmu_src/arm/chain_slice.c"}


def c_sources() -> list[str]:
    listed = subprocess.run(["git", "ls-files", "*.c", "*.h"], cwd=ROOT, capture_output=True,
                            text=True, check=True).stdout.split()
    return sorted(f for f in listed if f not in GENERATED)


def test_c_sources_are_found():
    files = c_sources()
    assert "fmu_src/arm/arm.h" in files and "fmu_src/common/fmu_common.c" in files


def test_c_sources_follow_clang_format():
    exe = shutil.which("clang-format")
    assert exe, "clang-format not found: bash scripts/setup.sh installs it (Debian clang-format)"
    run = subprocess.run([exe, "--dry-run", "--Werror", "--style=file", *c_sources()], cwd=ROOT,
                         capture_output=True, text=True)
    assert run.returncode == 0, ("C files differ from .clang-format (fix: clang-format -i <file>):\n"
                                 + run.stderr[:4000])
