"""The fast subset of the stiff and extreme suite (docs/report.md, "Stiff and extreme suite");
each case runs in its own process through the ContinuumArm FMU. The full suite:
`python -m contarm extreme`."""
from __future__ import annotations

import math

import pytest

from contarm.cosim.fmu import Status
from contarm.cosim.openloop import TIMEOUT
from contarm.studies import extreme
from contarm import paths

pytestmark = pytest.mark.skipif(not paths.arm_fmu(check=False).exists(), reason="arm FMU not built")

FAST = [c for c in extreme.cases() if c.fast]
# Cases known to fail with the current FMU (name -> reason); empty since the FMU bounds the
# limit events per communication step (the paper's law used to hang at l_max).
KNOWN: dict[str, str] = {}
# The fast cases that end in a clean fmi2Discard (docs/results/report.md): the paper's law
# chatters at l_max (more limit events in a step than the FMU allows), RK4 beyond its stability
# limit, and two of the five random seeds; every other fast case runs to its end with fmi2OK.
DISCARDS = {"paper_law_50N", "k2_1e8_rk4_unstable", "random_5"}


def test_fast_subset_is_fast_and_covers_the_extreme_cases():
    names = {c.name for c in FAST}
    for needed in ("k2_1e8", "lmin_negative", "no_damping_1s", "pure_elongation_lmax",
                   "near_straight", "beyond_pi_5kN", "water_x10", "step_1e4N", "comm_step_1s",
                   "comm_step_1e-7s_short", "random_5", "paper_law_50N"):
        assert needed in names
    assert sum(min(c.timeout, 20.0) for c in FAST) < 400
    assert DISCARDS <= names


@pytest.mark.parametrize("case", FAST, ids=[c.name for c in FAST])
def test_case(case):
    if case.name in KNOWN:
        pytest.xfail(KNOWN[case.name])
    r = extreme.run_in_subprocess(case)
    assert r["ok"], r["why"]
    assert r["status"] == (Status.DISCARD if case.name in DISCARDS else Status.OK), r["why"]
    if r["status"] == Status.OK:
        assert math.isfinite(r["l_max"]) and math.isfinite(r["l_min"])
    else:   # a clean stop: the FMU said why in its log
        assert any("clean fmi2Discard" in w for w in r["why"]), r["why"]
    if case.expect.startswith("drift<"):
        assert r["drift_ok"], r["why"]


def test_a_crash_is_a_fail(monkeypatch):
    """The harness turns a dying child into FAIL (not an exception)."""
    import subprocess
    import sys

    commands = []

    def fake_run(*a, **k):
        commands.append(a[0])
        return subprocess.CompletedProcess(a[0], -11, "", "Segmentation fault")
    monkeypatch.setattr(subprocess, "run", fake_run)
    r = extreme.run_in_subprocess(FAST[0])
    assert not r["ok"] and r["status"] == extreme.CRASH and "crash" in r["why"][0]
    assert "exit code -11" in r["why"][0] and "Segmentation fault" in r["why"][0]
    # the case ran in a child of this interpreter, not in this process
    assert commands == [[sys.executable, "-m", "contarm.studies.extreme", "--case",
                         FAST[0].name, "--json"]]


def test_hang_is_a_fail(monkeypatch):
    import subprocess

    def fake_run(*a, **k):
        raise subprocess.TimeoutExpired(a[0], k.get("timeout", 0))
    monkeypatch.setattr(subprocess, "run", fake_run)
    r = extreme.run_in_subprocess(FAST[0])
    assert not r["ok"] and r["status"] == TIMEOUT and "hang" in r["why"][0]
