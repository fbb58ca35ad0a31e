"""The Signal FMU (fmu_src/signal/, the reference-signal source of the SSP packages) computes
the scene signals of contarm/cosim/signals.py bit for bit: every form, at and around its
switching times; it refuses invalid parameters with a message; its state round-trips; and all
of it again against the AddressSanitizer build (build/asan/Signal.fmu)."""
from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Iterator

import pytest
from fmpy.fmi1 import FMICallException

from contarm.cosim import signals as sig
from contarm.cosim.signal_source import fmu_parameters

from fmu_host import ROOT, run_pytest_under_asan
from support import build
from support.signal_fmu import FMU, SignalFMU

ASAN_FMU = build.fmu("Signal", asan=True)
pytestmark = pytest.mark.skipif(not FMU.is_file(), reason="build the FMUs first: bash scripts/build.sh")

SIGNALS: dict[str, sig.Signal] = {
    "constant": sig.Constant(-0.25),
    "step": sig.Step(t0=0.2, before=0.01, after=0.031),
    "ramp-open": sig.Ramp(slope=0.3, t0=0.1, offset=-0.002),
    "ramp-held": sig.Ramp(slope=-2.5, t0=0.05, t1=0.33, offset=1.0),
    "ramp-after": sig.Ramp(slope=1.7, t0=0.0, t1=0.4, offset=0.0, after=0.2),
    "table": sig.Table(times=(0.1, 0.15, 0.5, 0.7), values=(1.0, -3.0, 2.5, 0.125)),
    "sines": sig.Sines(amplitudes=(0.01, 0.003, 1e-4), frequencies=(1.5, 7.0, 40.0),
                       phases=(0.0, 0.3, -1.2), offset=0.02),
    "sines-no-phase": sig.Sines(amplitudes=(2.0,), frequencies=(0.25,)),
}


def _times() -> Iterator[tuple[float, float]]:
    """(t, h): steps over [0, 1] of 1e-3, time advanced by addition as the masters do (the
    switching times themselves: test_switching_times_are_right_continuous)."""
    t = 0.0
    for _ in range(1000):
        yield t, 1e-3
        t += 1e-3


@pytest.mark.parametrize("name", SIGNALS)
def test_the_fmu_computes_the_python_signal_bit_for_bit(name: str) -> None:
    s = SIGNALS[name]
    f = SignalFMU(fmu_parameters(s))
    try:
        assert f.y() == s.value(0.0)
        for t, h in _times():
            f.fmu.doStep(t, h)
            assert f.y() == s.value(t + h), (name, t + h)
    finally:
        f.close()


@pytest.mark.parametrize("name", ["step", "ramp-held", "ramp-after", "table"])
def test_switching_times_are_right_continuous(name: str) -> None:
    s = SIGNALS[name]
    switches = {"step": [0.2], "ramp-held": [0.05, 0.33], "ramp-after": [0.4],
                "table": [0.1, 0.15, 0.5, 0.7]}[name]
    for ts in switches:
        for t in (math.nextafter(ts, -1.0), ts):
            f = SignalFMU(fmu_parameters(s), start=t)   # y at the start time t
            try:
                assert f.y() == s.value(t), (name, t)
            finally:
                f.close()
    if name != "ramp-held":   # a jump there (a held ramp is continuous)
        assert s.value(switches[-1]) != s.value(math.nextafter(switches[-1], -1.0))


def test_invalid_parameters_are_refused_with_a_message() -> None:
    with pytest.raises(FMICallException):
        SignalFMU({"kind": 3, "n_points": 3, "times[1]": 0.0, "times[2]": 0.5, "times[3]": 0.5})
    with pytest.raises(FMICallException):
        SignalFMU({"kind": 5})
    r = subprocess.run([sys.executable, "-c", (
        "import sys; sys.path.insert(0, 'tests'); from support.signal_fmu import SignalFMU\n"
        "SignalFMU({'kind': 3, 'n_points': 2, 'times[1]': 1.0, 'times[2]': 1.0}, logging=True)")],
        capture_output=True, text=True, cwd=str(Path(__file__).resolve().parents[1]))
    assert "times[2] = 1: must be > times[1] = 1" in r.stdout + r.stderr


def test_a_table_longer_than_the_fmu_takes_is_refused() -> None:
    from contarm.cosim.master import MasterError
    with pytest.raises(MasterError, match="at most 32"):
        fmu_parameters(sig.Table(times=tuple(float(k) for k in range(33)), values=(0.0,) * 33))


def test_state_round_trip() -> None:
    f = SignalFMU(fmu_parameters(SIGNALS["step"]))
    try:
        f.fmu.doStep(0.0, 0.1)
        state = f.fmu.getFMUstate()
        blob = f.fmu.serializeFMUstate(state)
        f.fmu.doStep(0.1, 0.15)
        assert f.y() == 0.031
        f.fmu.setFMUstate(f.fmu.deSerializeFMUstate(blob))
        assert f.y() == 0.01
        f.fmu.doStep(0.1, 0.1)
        assert f.y() == 0.031
        f.fmu.freeFMUstate(state)
    finally:
        f.close()


def test_fmpy_validate_is_clean() -> None:
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(FMU)) == []


@pytest.mark.skipif(bool(os.environ.get("CONTARM_SIGNAL_FMU")) or not ASAN_FMU.is_file(),
                    reason="already the sanitizer run, or no build/asan/Signal.fmu")
def test_signal_tests_pass_against_the_asan_build() -> None:
    r = run_pytest_under_asan({"CONTARM_SIGNAL_FMU": str(ASAN_FMU)}, "-k", "not asan",
                              str(ROOT / "tests" / "test_signal_fmu.py"))
    assert r.returncode == 0, (r.stdout[-4000:] + r.stderr[-4000:])
    assert "AddressSanitizer" not in r.stderr
    assert " passed" in r.stdout
