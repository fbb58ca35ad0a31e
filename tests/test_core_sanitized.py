"""The core's C-level test, built with -fsanitize=address,undefined by CMake
(target arm_core_ctest): any out-of-bounds access, leak or undefined
behaviour aborts it with a non-zero status."""
from __future__ import annotations

import subprocess
from pathlib import Path

BINARY = Path(__file__).resolve().parent.parent / "build" / "bin" / "arm_core_ctest"


def test_core_under_address_and_undefined_behaviour_sanitizers():
    assert BINARY.exists(), f"{BINARY} missing: run `bash scripts/build.sh`"
    run = subprocess.run([str(BINARY)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-4000:]
    assert "all checks passed" in run.stdout
