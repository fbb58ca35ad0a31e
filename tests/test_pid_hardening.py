"""JointPID and the shared FMI glue against bad states, overflow and illegal calls (the
defects of tests/fuzz_model.py's DEFECTS).

- D1: a restored JointPID state is checked as the setters and the initialisation check what
  they take in (every value of its type, the parameters by the law's rules once initialised, a
  valid FMI state of this FMU, a finite time, a law state that the law can be in and whose
  output is finite); a bad one gives fmi2Error and changes no value of the instance;
- D4: the law never turns a non-finite value into a clamp value: a derivative filter whose gain
  Kd/T_f overflows is rejected at initialisation, and an overflow inside the law (an error,
  term or state beyond the doubles) is fmi2Error naming the channel, with the state as it
  was, so an overflowing integral cannot latch;
- D6 (both FMUs): after fmi2Error, also from an illegal call sequence, the instance is in the
  error state of FMI 2.0 (section 2.1.3): only the getters, fmi2SetDebugLogging, the FMU-state
  functions, fmi2Reset and fmi2FreeInstance are accepted;
- D7 (ContinuumArm): start values with L0 + l_start[i] <= 0 are rejected, and so is the step
  after.
"""
from __future__ import annotations

import math
import re
import struct
from pathlib import Path
from typing import Any

import pytest
from fmpy.fmi1 import FMICallException

from contarm.control.pid import JointPID, PIDParams
from contarm.cosim.fmu import FMU, Status
from support.fmu_helpers import Arm
from support.pid_fmu import PIDFMU, build_pid_fmu, drive as _drive

OK, ERROR = Status.OK, Status.ERROR
status_of = FMU.call  # the status of one FMU2Slave call
U = [f"u[{i}]" for i in (1, 2, 3)]

# The serialised JointPID state (fmu_src/pid/pid_state.c): the common header (magic and four
# uint32), uint32 FMI state, double time, double v[32] by value reference (the 17 of
# co-simulation, then model exchange's ydot and the law's states and rates), then the law's
# state: double integral[3], v_prev[3], x_filt[3], h_prev, int32 started.
AT = {"state": 20, "time": 24, "v": 32, "integral": 288, "v_prev": 312, "x_filt": 336,
      "h_prev": 360, "started": 368}
SIZE = 372
STEP_COMPLETE, STEP_FAILED, FATAL = 4, 8, 64


@pytest.fixture(scope="module")
def pid_fmu_path() -> Path:
    return build_pid_fmu()


@pytest.fixture
def pid(pid_fmu_path: Path):
    f = PIDFMU(pid_fmu_path, {"T_f": 1e-3})
    yield f
    f.fmu.freeInstance()


def _text(f: PIDFMU) -> str:
    return " | ".join(m for _, m in f.messages)


def _everything(f: PIDFMU) -> list[float]:
    """Every Real and Boolean value (the instance's values)."""
    reals = [v.valueReference for v in f.md.modelVariables if v.type == "Real"]
    bools = [v.valueReference for v in f.md.modelVariables if v.type == "Boolean"]
    return list(f.fmu.getReal(reals)) + [float(b) for b in f.fmu.getBoolean(bools)]


def _patched(blob: bytes, f: PIDFMU, field: str, value: float | int, index: int | str = 0
             ) -> bytes:
    data = bytearray(blob)
    if field in ("state", "started"):
        struct.pack_into("<I", data, AT[field], value & 0xFFFFFFFF)
    elif field == "v":
        struct.pack_into("<d", data, AT["v"] + 8 * f.vr[str(index)], value)
    else:
        struct.pack_into("<d", data, AT[field] + 8 * int(index), value)
    return bytes(data)


# ------------------------------------------------------------ D1: restored states

BAD_STATES = [
    ("state", 0, 0, "invalid FMI state 0"),
    ("state", FATAL, 0, "invalid FMI state 64"),
    ("state", -2**31, 0, "invalid FMI state 2147483648"),
    ("state", -1, 0, "invalid FMI state 4294967295"),
    ("state", STEP_FAILED, 0, "invalid FMI state 8"),  # the PID never discards a step
    ("time", math.nan, 0, "time = nan"),
    ("time", -math.inf, 0, "time = -inf"),
    ("v", math.nan, "Kp", "Kp = nan in the saved state: not a finite number"),
    ("v", -math.inf, "u_max", "u_max = -inf in the saved state: not a finite number"),
    ("v", 0.5, "derivative_on_measurement", "not a Boolean"),
    ("v", 80.0, "u_min", "u_min = 80: must be <= u_max = 50"),
    ("v", -1.0, "T_f", "T_f = -1: must be >= 0"),
    ("v", 1e-310, "T_f", "Kd/T_f"),
    ("integral", math.nan, 1, "channel 2: integral = nan"),
    ("x_filt", math.inf, 2, "x_filt = inf: not finite"),
    ("integral", 1e308, 0, "channel 1: Ki*I = inf: not finite"),  # the law cannot get there
    ("h_prev", 0.0, 0, "h_prev = 0: must be > 0 and finite after a step"),
    ("started", 2, 0, "started = 2: not 0 or 1"),
]


@pytest.mark.parametrize("field,value,index,text", BAD_STATES,
                         ids=[f"{b[0]}-{b[2]}-{b[1]}" for b in BAD_STATES])
def test_bad_restored_state_is_an_error_and_changes_nothing(pid, field, value, index, text):
    _drive(pid, 20)
    good = pid.fmu.getFMUstate()
    blob = bytes(pid.fmu.serializeFMUstate(good))
    assert len(blob) == SIZE
    t0, before = pid.t, _everything(pid)
    reference = _drive(pid, 10, 20)
    pid.fmu.setFMUstate(good)
    pid.t = t0
    assert status_of(pid.fmu.deSerializeFMUstate, _patched(blob, pid, field, value, index)) \
        == ERROR
    assert text in _text(pid)
    assert _everything(pid) == before  # the getters work in the error state: nothing changed
    assert status_of(pid.fmu.doStep, pid.t, 1e-4) == ERROR  # the error state
    pid.fmu.setFMUstate(good)  # FMI 2.0: an error is left by restoring a good state
    assert _drive(pid, 10, 20) == reference
    pid.fmu.freeFMUstate(good)


def test_law_state_before_the_first_step_must_be_the_initial_one(pid_fmu_path):
    """A state saved before initialisation (or before the first step) has the law's initial
    state: zeros, not started. A blob that says otherwise is no state of this FMU."""
    f = PIDFMU.__new__(PIDFMU)
    PIDFMU.__init__(f, pid_fmu_path)
    f.fmu.reset()
    try:
        s = f.fmu.getFMUstate()  # instantiated
        blob = bytes(f.fmu.serializeFMUstate(s))
        for field, value, index, text in [("started", 1, 0, "started = 1 before initialisation"),
                                          ("integral", 1.0, 0, "not the initial law state"),
                                          ("h_prev", 1e-3, 0, "not the initial law state")]:
            bad = _patched(blob, f, field, value, index)
            if field != "started":
                bad = _patched(bad, f, "started", 0)
            assert status_of(f.fmu.deSerializeFMUstate, bad) == ERROR
            assert text in _text(f)
        f.fmu.setFMUstate(s)  # the good one restores; parameters are checked at
        f.fmu.setReal([f.vr["u_min"]], [80.0])  # initialisation, as the setters' are
        f.fmu.enterInitializationMode()
        assert status_of(f.fmu.exitInitializationMode) == ERROR
        assert "u_min = 80: must be <= u_max = 50" in _text(f)
        f.fmu.freeFMUstate(s)
    finally:
        f.fmu.freeInstance()


# ------------------------------------------------------------ D4: no NaN, no latch

def test_filter_gain_that_overflows_is_rejected_at_initialisation(pid_fmu_path):
    """T_f = 1e-310 made Kd/T_f = inf and D = inf*0 = NaN, which the clamp turned into
    u = u_min with fmi2OK."""
    f = PIDFMU.__new__(PIDFMU)
    with pytest.raises(FMICallException) as exc:
        PIDFMU.__init__(f, pid_fmu_path, {"T_f": 1e-310})
    assert (exc.value.function, exc.value.status) == ("fmi2ExitInitializationMode", ERROR)
    assert "invalid parameter: T_f = 1e-310: the filter gain Kd/T_f = inf is not finite" \
        in _text(f)
    f.fmu.freeInstance()
    assert PIDParams(T_f=1e-310).validate() == [
        "T_f = 1e-310: the filter gain Kd/T_f = inf is not finite"]
    # the rule is the gain's: without a derivative gain any T_f >= 0 is fine
    f = PIDFMU(pid_fmu_path, {"T_f": 1e-310, "Kd": 0.0})
    try:
        _drive(f, 3)
        assert f.outputs() == _twin_outputs(3, T_f=1e-310, Kd=0.0)
    finally:
        f.fmu.freeInstance()


def _twin_outputs(n: int, **params: Any) -> list[float]:
    """The Python twin driven as _drive drives the FMU: u after n steps."""
    law = JointPID(PIDParams(**params))
    for k in range(n):
        law.set_inputs([0.031, 0.01, 0.0], [0.03 - 1e-3 * (k % 7), 0.009 + 1e-4 * k, 0.0])
        law.outputs()
        law.do_step(1e-4)
    return law.outputs()


@pytest.mark.parametrize("r,y,text", [
    ([1e308, 0.0, 0.0], [-1e308, 0.0, 0.0], "channel 1: e = inf"),
    ([0.0, 1e306, 0.0], [0.0, 0.0, 0.0], "channel 2: e = 1e+306, Kp*e = inf"),
], ids=["error-overflows", "P-term-overflows"])
def test_overflow_in_the_law_is_an_error_not_a_clamp_value(pid, r, y, text):
    _drive(pid, 5)
    good = pid.fmu.getFMUstate()
    t0, ref = pid.t, _drive(pid, 3, 5)
    pid.fmu.setFMUstate(good)
    pid.t = t0
    pid.set_inputs(r, y)
    assert status_of(pid.fmu.getReal, [pid.vr[u] for u in U]) == ERROR  # was u_max, OK
    assert text in _text(pid)
    pid.fmu.setFMUstate(good)
    pid.set_inputs(r, y)
    assert status_of(pid.fmu.doStep, pid.t, 1e-4) == ERROR  # the step takes nothing in
    assert pid.messages[-1][1].endswith("not finite")
    pid.fmu.setFMUstate(good)
    assert _drive(pid, 3, 5) == ref
    pid.fmu.freeFMUstate(good)
    law = JointPID(PIDParams(T_f=1e-3))  # the twin refuses the same
    law.set_inputs(r, y)
    with pytest.raises(ValueError, match=re.escape(text)):
        law.outputs()
    with pytest.raises(ValueError, match="not finite"):
        law.do_step(1e-4)


def test_integral_cannot_latch(pid_fmu_path):
    """D4's sequence: r = 1e308, y = -1e308 for two steps drove the integral to +inf
    (through a NaN derivative, with fmi2OK), and u then stayed at u_max for any error."""
    f = PIDFMU(pid_fmu_path)
    try:
        before = f.fmu.getFMUstate()
        f.set_inputs([1e308, 0.0, 0.0], [-1e308, 0.0, 0.0])
        assert status_of(f.fmu.doStep, 0.0, 1e-3) == ERROR
        f.fmu.setFMUstate(before)  # out of the error state
        f.set_inputs([1e-4, 0.0, 0.0], [0.0, 0.0, 0.0])
        f.do_step(1e-3)
        law = JointPID(PIDParams())
        law.set_inputs([1e-4, 0.0, 0.0], [0.0, 0.0, 0.0])
        law.do_step(1e-3)
        u = f.outputs()
        assert u == law.outputs() and 2.0 < u[0] < 2.01  # Kp e + Ki I = 2 + 0.004 N
        f.fmu.freeFMUstate(before)
    finally:
        f.fmu.freeInstance()


# ------------------------------------------------------------ D6: the error state

ILLEGAL = [
    ("enter-init", lambda slave: slave.enterInitializationMode()),
    ("exit-init", lambda slave: slave.exitInitializationMode()),
    ("setup", lambda slave: slave.setupExperiment(startTime=0.0)),
]


class _Instance:
    """An initialised instance of either FMU with its last log message."""

    def __init__(self, which: str, path: Path) -> None:
        if which == "JointPID":
            self.pid = PIDFMU(path)
            self.slave, self.input = self.pid.fmu, self.pid.vr["r[1]"]
        else:
            self.arm = Arm(logging_on=True).init()
            self.slave, self.input = self.arm.fmu, self.arm.vr("tau_e[1]")
        self.which = which

    def last(self) -> str:
        if self.which == "JointPID":
            return self.pid.messages[-1][1]
        return self.arm.log.records[-1][2]


@pytest.mark.parametrize("name,illegal", ILLEGAL, ids=[i[0] for i in ILLEGAL])
@pytest.mark.parametrize("which", ["JointPID", "ContinuumArm"])
def test_illegal_call_puts_the_instance_in_the_error_state(pid_fmu_path, which, name, illegal):
    f = _Instance(which, pid_fmu_path)
    slave = f.slave
    try:
        assert status_of(slave.doStep, 0.0, 1e-3) == OK
        assert status_of(illegal, slave) == ERROR
        assert "illegal call sequence (state stepComplete)" in f.last()
        for forbidden in (lambda: slave.doStep(1e-3, 1e-3),
                          lambda: slave.setReal([f.input], [1.0]), slave.terminate):
            assert status_of(forbidden) == ERROR  # all of these were fmi2OK
            assert "illegal call sequence (state error)" in f.last()
        # allowed: the getters (values for debugging), logging, FMU states, Reset
        assert status_of(slave.getReal, [f.input]) == OK
        assert status_of(slave.setDebugLogging, True, []) == OK
        slave.freeFMUstate(slave.getFMUstate())
        assert status_of(slave.reset) == OK
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        assert status_of(slave.doStep, 0.0, 1e-3) == OK
    finally:
        slave.freeInstance()


def test_set_after_an_illegal_call_before_initialisation_is_an_error(pid_fmu_path):
    """The fuzzer's short case: exitInitializationMode while instantiated, then a setter."""
    f = PIDFMU.__new__(PIDFMU)
    PIDFMU.__init__(f, pid_fmu_path)
    try:
        f.fmu.reset()
        assert status_of(f.fmu.exitInitializationMode) == ERROR
        assert status_of(f.fmu.setReal, [f.vr["Kp"]], [1.0]) == ERROR
        assert "illegal call sequence (state error)" in _text(f)
        assert f.fmu.getReal([f.vr["Kp"]]) == [2e4]
    finally:
        f.fmu.freeInstance()


def test_free_instance_is_allowed_in_the_error_state(pid_fmu_path):
    f = PIDFMU(pid_fmu_path)
    assert status_of(f.fmu.enterInitializationMode) == ERROR
    f.fmu.freeInstance()  # no crash, no leak (the ASan build runs test_pid_asan)


# ------------------------------------------------------------ D7: start values

def test_l_start_below_minus_L0_is_rejected_and_so_is_the_step_after():
    a = Arm(logging_on=True)
    try:
        a.fmu.setupExperiment(startTime=0.0)
        a.set(l_start_1=-0.2)  # L0 = 0.15 m: an actuator of negative length
        a.fmu.enterInitializationMode()
        assert status_of(a.fmu.exitInitializationMode) == ERROR
        assert "l_start[1] = -0.2: L0 + l_start[1] must be > 0" in a.log.text()
        assert status_of(a.fmu.doStep, 0.0, 1e-3) == ERROR
        assert "illegal call sequence" in a.log.text()
    finally:
        a.fmu.freeInstance()
