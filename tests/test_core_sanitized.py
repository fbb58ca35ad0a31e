"""The core's C-level tests, built with -fsanitize=address,undefined by CMake (targets
arm_core_ctest for one section, arm_chain_ctest for the N-section arm): any out-of-bounds
access, leak or undefined behaviour aborts them with a non-zero status."""
from __future__ import annotations

import subprocess

import pytest

from support import build

BIN = build.BIN


@pytest.mark.parametrize("name", ["arm_core_ctest", "arm_chain_ctest"])
def test_core_under_address_and_undefined_behaviour_sanitizers(name):
    binary = BIN / name
    assert binary.exists(), f"{binary} missing: run `bash scripts/build.sh`"
    run = subprocess.run([str(binary)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-4000:]
    assert "all checks passed" in run.stdout
