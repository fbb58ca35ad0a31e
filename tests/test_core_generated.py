"""Generated code is what its generator writes: fmu_src/arm/planar_slice.c from
scripts/gen_planar_slice.py and fmu_src/arm/chain_slice.c from scripts/gen_chain_slice.py
(sympy)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("script", ["gen_planar_slice.py", "gen_chain_slice.py"])
def test_generated_file_is_current(script):
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / script), "--check"],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
