"""Model Exchange against FMI 2.0's state table, and what the FMUs do with states and
parameters the model cannot evaluate (docs/fmu.md, bad input).

- the state table of FMI 2.0 section 3.2.3: fmi2GetNominalsOfContinuousStates right after
  instantiation (allowed there), neither it nor fmi2GetDerivatives in initialisation mode,
  no co-simulation function on a model-exchange instance, fmi2SetInteger/Boolean/String not
  in continuous-time mode;
- huge but finite states (l = 1e300, ldot = 1e200): fmi2Discard (the importer may retry a
  smaller step), logged with status fmi2Discard in category logStatusDiscard, the instance
  usable afterwards;
- parameters that the model cannot evaluate (ContinuumArm3 m0[3] = 1e300, K_b[2] = 1.1e307):
  fmi2Error at fmi2ExitInitializationMode naming the parameter, in both interfaces; a saved
  state holding one is refused by fmi2DeSerializeFMUstate and fmi2SetFMUstate;
- fmi2SetBoolean with a value other than fmi2True/fmi2False: fmi2Warning naming the variable.

Also runs against the AddressSanitizer builds (CONTARM_FMU, CONTARM_FMU3, CONTARM_PID_FMU).
"""
from __future__ import annotations

import ctypes
import os
import struct
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest
from fmpy import calloc, free  # type: ignore[attr-defined]
from fmpy.fmi2 import (FMU2Model, FMU2Slave, fmi2CallbackAllocateMemoryTYPE,
                       fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE, fmi2EventInfo, fmi2FMUstate)

from contarm.cosim.fmu import extracted
from support import build

ARM_FMU = Path(os.environ.get("CONTARM_FMU", build.fmu("ContinuumArm")))
ARM3_FMU = Path(os.environ.get("CONTARM_FMU3", build.fmu("ContinuumArm3")))
PID_FMU = Path(os.environ.get("CONTARM_PID_FMU", build.fmu("JointPID")))
OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3


class Unit:
    """One instance (model exchange or co-simulation) with every log message kept as
    (status, category, message)."""

    def __init__(self, path: Path, me: bool = True) -> None:
        md, d = extracted(path)
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.log: list[tuple[int, str, str]] = []

        def logger(env: Any, inst: bytes, status: int, cat: bytes, msg: bytes) -> None:
            self.log.append((status, cat.decode(), msg.decode("utf-8", "replace")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._keep = (cb, logger)
        iface = md.modelExchange if me else md.coSimulation
        kind = FMU2Model if me else FMU2Slave
        self.m = kind(guid=md.guid, unzipDirectory=d, modelIdentifier=iface.modelIdentifier,
                      instanceName="u")
        self.m.instantiate(callbacks=cb, loggingOn=True)
        self.c = self.m.component
        self.nx = md.numberOfContinuousStates

    def raw(self, fn: str, *args: Any) -> int:
        """The status of a call that fmpy would turn into an exception (or not bind)."""
        f = getattr(self.m.dll, fn)
        f.restype = ctypes.c_int
        return int(f(ctypes.c_void_p(self.c), *args))

    def vector(self, fn: str, values: Any = None, n: int | None = None) -> tuple[int, np.ndarray]:
        n = self.nx if n is None else n
        a = (ctypes.c_double * max(n, 1))(*(values if values is not None else [0.0] * n))
        st = self.raw(fn, a, ctypes.c_size_t(n))
        return st, np.array(a[:n])

    def set(self, values: dict[str, float]) -> None:
        for k, v in values.items():
            self.m.setReal([self.vr[k]], [v])

    def init(self, values: dict[str, float] | None = None) -> int:
        self.m.setupExperiment(startTime=0.0)
        self.set(values or {})
        self.m.enterInitializationMode()
        return self.raw("fmi2ExitInitializationMode")

    def to_ct(self) -> "Unit":
        info = fmi2EventInfo()
        self.m.fmi2NewDiscreteStates(self.c, ctypes.byref(info))
        self.m.enterContinuousTimeMode()
        return self

    def messages(self, status: int | None = None) -> str:
        return "\n".join(m for s, _, m in self.log if status is None or s == status)

    def close(self) -> None:
        self.m.freeInstance()


@pytest.fixture
def units() -> Iterator[list[Unit]]:
    made: list[Unit] = []
    yield made
    for u in made:
        u.close()


def unit(units: list[Unit], path: Path, me: bool = True) -> Unit:
    u = Unit(path, me)
    units.append(u)
    return u


# ---------------------------------------------------------------- the state table

@pytest.mark.parametrize("path", [ARM_FMU, ARM3_FMU, PID_FMU], ids=lambda p: p.stem)
def test_nominals_right_after_instantiation(units: list[Unit], path: Path) -> None:
    """FMI 2.0 allows fmi2GetNominalsOfContinuousStates in the instantiated state; it was
    refused as an illegal call and killed the instance."""
    u = unit(units, path)
    st, before = u.vector("fmi2GetNominalsOfContinuousStates")
    assert st == OK, u.messages()
    assert np.all(np.isfinite(before)) and np.all(before > 0)
    assert u.init() == OK                     # the instance was not put into the error state
    st, after = u.vector("fmi2GetNominalsOfContinuousStates")
    assert st == OK and np.array_equal(before, after)


@pytest.mark.parametrize("path", [ARM_FMU, PID_FMU], ids=lambda p: p.stem)
@pytest.mark.parametrize("fn", ["fmi2GetDerivatives", "fmi2GetNominalsOfContinuousStates"])
def test_not_in_initialisation_mode(units: list[Unit], path: Path, fn: str) -> None:
    """The table allows neither in initialisation mode (they returned OK there), but it does
    allow the states and the event indicators."""
    u = unit(units, path)
    u.m.setupExperiment(startTime=0.0)
    u.m.enterInitializationMode()
    assert u.vector("fmi2GetContinuousStates")[0] == OK
    assert u.vector("fmi2GetEventIndicators", n=u.md.numberOfEventIndicators)[0] == OK
    assert u.vector(fn)[0] == ERROR
    assert "illegal call sequence (state initializationMode)" in u.messages(ERROR)
    assert u.raw("fmi2ExitInitializationMode") == ERROR          # the error state


@pytest.mark.parametrize("call", ["input_derivatives", "real_status", "cancel"])
def test_co_simulation_functions_on_a_model_exchange_instance(units: list[Unit],
                                                               call: str) -> None:
    u = unit(units, ARM_FMU)
    vr = (ctypes.c_uint * 1)(u.vr["tau_e[1]"])
    if call == "input_derivatives":           # its mask allowed the instantiated state
        order, val = (ctypes.c_int * 1)(1), (ctypes.c_double * 1)(1.0)
        st = u.raw("fmi2SetRealInputDerivatives", vr, ctypes.c_size_t(1), order, val)
    elif call == "real_status":               # its mask allowed the terminated state
        assert u.init() == OK
        u.m.terminate()
        x = ctypes.c_double()
        st = u.raw("fmi2GetRealStatus", ctypes.c_int(2), ctypes.byref(x))
    else:
        assert u.init() == OK
        st = u.raw("fmi2CancelStep")
    assert st == ERROR
    assert "a co-simulation function, but the instance is for model exchange" in \
        u.messages(ERROR)


def test_discrete_setters_not_in_continuous_time_mode(units: list[Unit]) -> None:
    u = unit(units, ARM_FMU)
    assert u.init() == OK
    vr, val = (ctypes.c_uint * 1)(), (ctypes.c_int * 1)()
    assert u.raw("fmi2SetBoolean", vr, ctypes.c_size_t(0), val) == OK      # event mode
    u.to_ct()
    assert u.raw("fmi2SetBoolean", vr, ctypes.c_size_t(0), val) == ERROR
    assert "illegal call sequence (state continuousTimeMode)" in u.messages(ERROR)


# ---------------------------------------------------------------- states it cannot evaluate

@pytest.mark.parametrize("path", [ARM_FMU, ARM3_FMU], ids=lambda p: p.stem)
@pytest.mark.parametrize("which, value", [("l", 1e300), ("ldot", 1e200), ("l", 1e154)])
def test_huge_finite_states_are_discards(units: list[Unit], path: Path, which: str,
                                         value: float) -> None:
    """They gave fmi2Error ("the core failed", "lddot[1] = -nan") and killed the instance."""
    u = unit(units, path)
    assert u.init() == OK
    u.to_ct()
    x = np.zeros(u.nx)
    x[0 if which == "l" else u.nx // 2] = value
    assert u.vector("fmi2SetContinuousStates", x)[0] == OK
    st, _ = u.vector("fmi2GetDerivatives")
    assert st == DISCARD, u.messages()
    assert ERROR not in {s for s, _, _ in u.log}
    assert all(c == "logStatusDiscard" for s, c, _ in u.log if s == DISCARD and c != "logCalls")
    assert any(c == "logStatusDiscard" for _, c, _ in u.log)
    outs = [u.vr["p_tip[1]"]]
    vrs, vals = (ctypes.c_uint * 1)(*outs), (ctypes.c_double * 1)()
    st = u.raw("fmi2GetReal", vrs, ctypes.c_size_t(1), vals)   # the outputs at that state
    assert st in (OK, DISCARD) and (st == DISCARD or np.isfinite(vals[0]))
    assert ERROR not in {s for s, _, _ in u.log}
    # the instance goes on: a smaller step, back to states it can evaluate
    assert u.vector("fmi2SetContinuousStates", np.zeros(u.nx))[0] == OK
    st, dx = u.vector("fmi2GetDerivatives")
    assert st == OK and np.all(np.isfinite(dx))
    assert np.all(np.isfinite(u.m.getReal(outs)))


def test_outside_the_model_is_logged_as_a_discard(units: list[Unit]) -> None:
    """fmi2Discard was logged with status fmi2Error in category logStatusError."""
    u = unit(units, ARM_FMU)
    assert u.init() == OK
    u.to_ct()
    L0 = u.m.getReal([u.vr["L0"]])[0]
    assert u.vector("fmi2SetContinuousStates", [-L0, 0, 0, 0, 0, 0])[0] == OK
    assert u.vector("fmi2GetDerivatives")[0] == DISCARD
    got = [(s, c) for s, c, m in u.log if "outside the model" in m and c != "logCalls"]
    assert got and all(sc == (DISCARD, "logStatusDiscard") for sc in got), u.log


@pytest.mark.parametrize("value", [1e300, 1e308])
def test_pid_states_it_cannot_evaluate_are_discards(units: list[Unit], value: float) -> None:
    u = unit(units, PID_FMU)
    assert u.init({"Ki": 1e10}) == OK
    u.to_ct()
    x = np.zeros(u.nx)
    x[0] = value
    assert u.vector("fmi2SetContinuousStates", x)[0] == OK
    st, _ = u.vector("fmi2GetDerivatives")          # Ki * integral overflows
    assert st == DISCARD and ERROR not in {s for s, _, _ in u.log}, u.messages()
    assert "the continuous law" in u.messages(DISCARD)
    assert u.vector("fmi2SetContinuousStates", np.zeros(u.nx))[0] == OK
    assert u.vector("fmi2GetDerivatives")[0] == OK


# ---------------------------------------------------------------- parameters it cannot evaluate

@pytest.mark.parametrize("me", [True, False], ids=["me", "cs"])
@pytest.mark.parametrize("name, value", [("m0[3]", 1e300), ("K_b[2]", 1.1e307)])
def test_parameters_it_cannot_evaluate_fail_initialisation(units: list[Unit], me: bool,
                                                           name: str, value: float) -> None:
    """m0[3] = 1e300 initialised with OK and the first getReal gave Error; K_b[2] = 1.1e307
    gave Discard at the first step."""
    u = unit(units, ARM3_FMU, me)
    assert u.init({name: value}) == ERROR
    text = u.messages(ERROR)
    assert f"invalid parameter: {name} = {value:g}: the model cannot be evaluated" in text
    assert text.count("the model cannot be evaluated") == 1       # only the culprit is named


def test_default_and_scene_parameters_still_initialise(units: list[Unit]) -> None:
    for params in ({}, {"in_water": 1.0, "d[1]": 15.0}, {"K_b[2]": 1e3, "m0[1]": 1.0}):
        u = unit(units, ARM3_FMU, me=False)
        bools = {k: v for k, v in params.items() if k == "in_water"}
        u.m.setupExperiment(startTime=0.0)
        u.set({k: v for k, v in params.items() if k not in bools})
        if bools:
            u.m.setBoolean([u.vr["in_water"]], [True])
        u.m.enterInitializationMode()
        assert u.raw("fmi2ExitInitializationMode") == OK, u.messages()


def _serialized(u: Unit) -> tuple[fmi2FMUstate, bytes]:
    s = fmi2FMUstate()
    u.m.fmi2GetFMUstate(u.c, ctypes.byref(s))
    return s, bytes(u.m.serializeFMUstate(s))


def _v_offset(blob: bytes, vr: int) -> int:
    """The byte offset of v[vr] in an arm state (arm_fmu/state.c: a 20-byte header, the FMI
    state bit, the time, then the values)."""
    return 20 + 4 + 8 + 8 * vr


def test_saved_state_with_a_parameter_it_cannot_evaluate_is_refused(units: list[Unit]
                                                                    ) -> None:
    """A corrupted ContinuumArm3 state whose K_b[2] became 1.1e307 was accepted by both
    fmi2DeSerializeFMUstate and fmi2SetFMUstate."""
    u = unit(units, ARM3_FMU, me=False)
    assert u.init() == OK
    u.m.doStep(0.0, 1e-3)
    s, blob = _serialized(u)
    off = _v_offset(blob, u.vr["K_b[2]"])
    assert struct.unpack_from("d", blob, off)[0] == u.m.getReal([u.vr["K_b[2]"]])[0]
    bad = bytearray(blob)
    struct.pack_into("d", bad, off, 1.1e307)
    st = fmi2FMUstate()
    buf = (ctypes.c_char * len(bad)).from_buffer(bad)
    status = u.raw("fmi2DeSerializeFMUstate", buf, ctypes.c_size_t(len(bad)), ctypes.byref(st))
    assert status == ERROR
    assert "K_b[2] = 1.1e+307: the model cannot be evaluated" in u.messages(ERROR)
    # the same bytes written into a live snapshot (an importer's memory corrupted)
    u.m.reset()
    assert u.init() == OK
    data = ctypes.cast(s, ctypes.c_void_p).value + ctypes.sizeof(ctypes.c_size_t)
    ctypes.memmove(data, bytes(bad), len(bad))
    u.log.clear()
    assert u.raw("fmi2SetFMUstate", s) == ERROR
    assert "K_b[2] = 1.1e+307: the model cannot be evaluated" in u.messages(ERROR)
    # an intact state still restores (from the error state)
    ctypes.memmove(data, blob, len(blob))
    assert u.raw("fmi2SetFMUstate", s) == OK
    u.m.fmi2FreeFMUstate(u.c, ctypes.byref(s))


# ---------------------------------------------------------------- Booleans

def test_booleans_other_than_true_and_false_warn(units: list[Unit]) -> None:
    """Any non-zero fmi2Boolean is taken as true; other values than 1 now say so."""
    u = unit(units, ARM_FMU, me=False)
    u.m.setupExperiment(startTime=0.0)
    vr, val = (ctypes.c_uint * 1)(u.vr["in_water"]), (ctypes.c_int * 1)(2)
    assert u.raw("fmi2SetBoolean", vr, ctypes.c_size_t(1), val) == WARNING
    assert "in_water = 2: neither fmi2True (1) nor fmi2False (0), taken as fmi2True" in \
        u.messages(WARNING)
    val[0] = 1
    assert u.raw("fmi2SetBoolean", vr, ctypes.c_size_t(1), val) == OK
    u.m.enterInitializationMode()
    assert u.m.getBoolean([u.vr["in_water"]])[0]
