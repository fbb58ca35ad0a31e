"""Generated code is what its generator writes: fmu_src/arm/planar_slice.c
from scripts/gen_planar_slice.py (sympy)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_planar_slice_is_generated():
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "gen_planar_slice.py"), "--check"],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
