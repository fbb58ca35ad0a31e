"""The build directory of the checkout under test and the products the tests look for in it.

One place for every path into the build: ``contarm.paths.build_dir()`` (``build/``, or
``$CONTARM_BUILD_DIR``), as the package itself finds it. Module-level constants, because
``skipif`` marks need them at collection; tests that need the directory at run time take the
``build_dir`` fixture of ``tests/conftest.py`` (the same path).
"""
from __future__ import annotations

from pathlib import Path

from contarm import paths

ROOT = Path(__file__).resolve().parents[2]
BUILD = paths.build_dir()
ASAN = BUILD / "asan"                    # the AddressSanitizer builds of the FMUs
BIN = BUILD / "bin"                      # generators, test and benchmark programs
LIB = BUILD / "lib"                      # the core's shared libraries
TEST_CACHE = BUILD / "test_cache"        # slow reference solutions the tests keep


def fmu(name: str, asan: bool = False) -> Path:
    """build/<name>.fmu (build/asan/<name>.fmu for the sanitizer build)."""
    return (ASAN if asan else BUILD) / f"{name}.fmu"
