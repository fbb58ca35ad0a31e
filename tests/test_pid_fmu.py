"""JointPID FMU: modelDescription agrees with the C table, validation, bad input, FMU state."""
from __future__ import annotations

import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from typing import Callable

import pytest
from fmpy.fmi1 import FMICallException

from contarm.control.pid import PID_PARAM_ROWS
from contarm.cosim.fmu import Status
from support.pid_fmu import PIDFMU, build_pid_fmu, drive


@pytest.fixture(scope="module")
def pid_fmu_path() -> Path:
    return build_pid_fmu()


def test_model_description_agrees_with_the_table(pid_fmu_path: Path) -> None:
    """Inputs r, y, output u, then the law's parameters in table order (value references
    from 1, as the Python twin of the FMU has them), then model exchange's variables (the
    input ydot, the states and their rates); u feeds through from r, y and ydot and depends
    on the states of its channel."""
    with zipfile.ZipFile(pid_fmu_path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    svs = root.find("ModelVariables").findall("ScalarVariable")
    io = [f"{n}[{i}]" for n in ("r", "y", "u") for i in (1, 2, 3)]
    params = [name for row in PID_PARAM_ROWS for name in row.element_names()]
    me = [f"{n}[{i}]" for n in ("ydot", "integral", "x_filt", "integral_rate", "x_filt_rate")
          for i in (1, 2, 3)]
    assert [sv.get("name") for sv in svs] == io + params + me
    assert [int(sv.get("valueReference")) for sv in svs] == list(range(1, len(svs) + 1))
    for sv in svs[:6]:
        assert (sv.get("causality"), sv.get("variability"), sv[0].get("start")) == \
            ("input", "continuous", "0")
    for sv in svs[6:9]:
        assert (sv.get("causality"), sv.get("initial"), sv[0].get("start")) == \
            ("output", "calculated", None)
    index = {sv.get("name"): str(i + 1) for i, sv in enumerate(svs)}
    outs = root.find("ModelStructure").find("Outputs").findall("Unknown")
    assert [(u.get("index"), u.get("dependencies")) for u in outs] == [
        (index[f"u[{i}]"], " ".join(index[f"{n}[{i}]"] for n in ("r", "y", "ydot", "integral",
                                                                 "x_filt")))
        for i in (1, 2, 3)]
    # the defaults of the table are those of docs/model.md section 7
    start = {sv.get("name"): sv[0].get("start") for sv in svs}
    assert [float(start[n]) for n in ("Kp", "Ki", "Kd", "u_min", "u_max")] == \
        [2e4, 4e4, 1e2, 0.0, 50.0]


def test_fmpy_validate_is_clean(pid_fmu_path: Path) -> None:
    out = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(pid_fmu_path)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "No problems found" in out.stdout


def test_exports_only_fmi2(pid_fmu_path: Path, tmp_path: Path) -> None:
    with zipfile.ZipFile(pid_fmu_path) as z:
        z.extract("binaries/linux64/JointPID.so", tmp_path)
    so = tmp_path / "binaries/linux64/JointPID.so"
    syms = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True,
                          text=True, check=True).stdout.split("\n")
    names = [l.split()[-1] for l in syms if l.strip() and l.split()[1] in "TtDdBbRr"]
    assert names and all(n.startswith("fmi2") for n in names), names
    assert len(names) == 44       # every FMI 2.0 function: both interfaces


def _messages(f: PIDFMU) -> str:
    return " | ".join(m for _, m in f.messages)


def test_nan_input_is_an_error_naming_it(pid_fmu_path: Path) -> None:
    f = PIDFMU(pid_fmu_path)
    try:
        with pytest.raises(FMICallException) as exc:
            f.fmu.setReal([f.vr["y[2]"]], [float("nan")])
        assert exc.value.status == Status.ERROR
        assert "y[2] = nan: not a finite number" in _messages(f)
    finally:
        f.close()


@pytest.mark.parametrize("name,value,function,text", [
    ("T_f", -1.0, "fmi2ExitInitializationMode", "invalid parameter: T_f = -1: must be >= 0"),
    ("u_min", 80.0, "fmi2ExitInitializationMode",
     "invalid parameter: u_min = 80: must be <= u_max = 50"),
    ("Kd", float("inf"), "fmi2SetReal", "Kd = inf: not a finite number"),
])
def test_invalid_parameter_rejected_with_message(pid_fmu_path: Path, name: str, value: float,
                                                 function: str, text: str) -> None:
    f = PIDFMU.__new__(PIDFMU)
    with pytest.raises(FMICallException) as exc:
        PIDFMU.__init__(f, pid_fmu_path, {name: value})
    assert exc.value.status == Status.ERROR
    assert exc.value.function == function
    assert text in _messages(f)
    f.fmu.freeInstance()


@pytest.mark.parametrize("calls", [
    [(lambda f: f.fmu.getReal([99]), "unknown value reference 99 of type Real")],
    [(lambda f: f.fmu.setReal([f.vr["Kp"]], [1.0]), "Kp is a fixed parameter")],
    [(lambda f: f.fmu.doStep(0.5, 1e-3),
      "currentCommunicationPoint = 0.5 does not match the time 0")],
    [(lambda f: f.fmu.doStep(0.0, -1e-3), "communicationStepSize = -0.001: must be > 0"),
     # the instance is now in the error state
     (lambda f: f.fmu.doStep(0.0, 1e-3), "illegal call sequence")],
], ids=["unknown-vr", "fixed-parameter", "wrong-time", "bad-step-then-error-state"])
def test_wrong_calls_are_errors(pid_fmu_path: Path,
                                calls: list[tuple[Callable[[PIDFMU], object], str]]) -> None:
    f = PIDFMU(pid_fmu_path)
    try:
        for call, text in calls:
            with pytest.raises(FMICallException):
                call(f)
            assert text in _messages(f)
    finally:
        f.close()


def test_state_get_set_and_serialise(pid_fmu_path: Path) -> None:
    f = PIDFMU(pid_fmu_path, {"T_f": 1e-3})
    try:
        drive(f, 20)
        state = f.fmu.getFMUstate()
        t0 = f.t
        ref = drive(f, 30, 20)
        f.fmu.setFMUstate(state)
        f.t = t0
        assert drive(f, 30, 20) == ref                      # bit-identical continuation
        blob = f.fmu.serializeFMUstate(state)
        # header (magic and 4 uint32), FMI state, time, the 31 values (by value reference,
        # from 1), integral, v_prev, x_filt, h_prev, started
        assert len(blob) == 4 + 4 * 4 + 4 + 8 + 8 * 32 + 8 * 10 + 4
        state2 = f.fmu.deSerializeFMUstate(blob)
        f.fmu.setFMUstate(state2)
        f.t = t0
        assert drive(f, 30, 20) == ref
        bad = bytearray(blob)
        bad[0] ^= 0xFF
        with pytest.raises(FMICallException):
            f.fmu.deSerializeFMUstate(bytes(bad))
        assert "not a JointPID state (bad magic)" in _messages(f)
        bad = bytearray(blob)
        bad[4] += 1                                             # another layout version
        with pytest.raises(FMICallException):
            f.fmu.deSerializeFMUstate(bytes(bad))
        assert "state layout version 3" in _messages(f)
        with pytest.raises(FMICallException):
            f.fmu.deSerializeFMUstate(blob[:-1])
        assert f"serialised state of {len(blob) - 1} bytes" in _messages(f)
        bad = bytearray(blob)                                   # v[vr] at 32 + 8 vr
        struct.pack_into("<d", bad, 32 + 8 * f.vr["Kp"], float("nan"))
        with pytest.raises(FMICallException):
            f.fmu.deSerializeFMUstate(bytes(bad))
        assert "Kp = nan in the saved state: not a finite number" in _messages(f)
    finally:
        f.fmu.freeInstance()
