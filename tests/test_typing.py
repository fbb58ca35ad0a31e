"""The package is typed: ``python -m mypy contarm`` reports no issues (the README says so).

mypy's settings are pyproject.toml's ``[tool.mypy]``; its cache lives in the build directory,
so that a second run checks only what changed.
"""
from __future__ import annotations

import subprocess
import sys

import pytest

from support.build import BUILD, ROOT

pytest.importorskip("mypy", reason="mypy is not installed: scripts/setup.sh installs it")


@pytest.mark.slow
def test_mypy_reports_no_issues() -> None:
    r = subprocess.run([sys.executable, "-m", "mypy", "--cache-dir", str(BUILD / "mypy_cache"),
                        "contarm"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-6000:] + r.stderr[-2000:]
    assert "Success: no issues found" in r.stdout
