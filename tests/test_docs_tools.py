"""docs/tools.md: the Python examples for fmpy, libcosim and ecos run as printed, and give the
same l[1] at 1 s as one another and as the contarm master, to 1e-9 m."""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from contarm import paths
from contarm.cosim.fmu import FMU

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "tools.md"
pytestmark = pytest.mark.skipif(not paths.have_fmus(), reason="build the FMUs first: bash scripts/build.sh")


def _examples() -> dict[str, str]:
    """The ```python blocks of the page, by the section they are in."""
    out: dict[str, str] = {}
    section = ""
    for part in re.split(r"(^## .*$)", PAGE.read_text(), flags=re.M):
        if part.startswith("## "):
            section = part[3:].strip()
        for block in re.findall(r"```python\n(.*?)```", part, flags=re.S):
            out[section] = block
    return out


def _run(code: str) -> float:
    r = subprocess.run([sys.executable, "-c", code], cwd=str(ROOT), capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    m = re.search(r"^l\[1\]\(1 s\) = (?:np\.float64\()?([-0-9.e]+)\)?$", r.stdout, flags=re.M)
    assert m, r.stdout[-2000:]
    return float(m.group(1))


def _master() -> float:
    fmu = FMU(paths.arm_fmu(), "arm")
    try:
        assert not fmu.setup({"tau_e[1]": 5.0, "in_water": False}, stop=1.0).failed
        for k in range(1000):
            assert not fmu.do_step(1e-3, k * 1e-3).failed
        return fmu.get_real(fmu.vrs(["l[1]"]))[0]
    finally:
        fmu.close()


def test_every_tool_example_runs_and_agrees() -> None:
    examples = _examples()
    assert set(examples) >= {"fmpy (Python)", "libcosim (Open Simulation Platform)",
                             "ecos (Python: ecospy)"}
    values = {name: _run(code) for name, code in examples.items()}
    ref = _master()
    assert 0.006 < ref < 0.0063   # 5 N on actuator 1 against k1 = 700 N/m and the weight
    # 1e-9 m, not bit for bit: a tool that tells the FMU no stop time (libcosim) lets the arm's
    # last internal step run past 1 s (overstep, the default) and interpolate there, which
    # moves l[1] at the solver's error (rtol 1e-6 on a 6 mm stroke: ~1e-10 m seen)
    for name, v in values.items():
        assert abs(v - ref) < 1e-9, (name, v, ref)


@pytest.mark.slow   # a cargo build: the longest test of the suite
@pytest.mark.skipif(shutil.which("cargo") is None,
                    reason="no cargo on this machine: the Rust fmi crate cannot be built")
def test_rust_fmi_crate_runs_the_example() -> None:
    """scripts/check_rust_fmi.sh: the docs/tools.md example with the Rust `fmi` crate (built
    from crates.io, about a minute the first time) agrees with the contarm master to 1e-10 m
    and reads the `local` solver statistics."""
    r = subprocess.run(["bash", str(ROOT / "scripts" / "check_rust_fmi.sh")], cwd=str(ROOT),
                       capture_output=True, text=True, timeout=1200)
    assert r.returncode == 0, r.stderr[-2000:]
    value = float(re.search(r"^l\[1\]\(1 s\) = ([-0-9.e]+)$", r.stdout, flags=re.M).group(1))
    assert abs(value - _master()) < 1e-10
    assert int(re.search(r"^n_steps = (\d+)$", r.stdout, flags=re.M).group(1)) > 100
