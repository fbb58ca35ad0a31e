"""The build products every other test file needs. Several files skip their
tests when an FMU is missing (so that one can run pytest on part of the
tree); this test makes sure the full suite never passes on such skips."""
from __future__ import annotations


import pytest

from support import build

BUILD = build.BUILD
PRODUCTS = ["ContinuumArm.fmu", "JointPID.fmu", "Signal.fmu", "asan/ContinuumArm.fmu",
            "asan/JointPID.fmu", "lib/libarm_core.so", "lib/libarm_core_baseline.so",
            "bin/arm_core_ctest", "bin/arm_core_bench"]


@pytest.mark.parametrize("name", PRODUCTS)
def test_built(name):
    assert (BUILD / name).is_file(), f"build/{name} missing: run `bash scripts/build.sh`"
