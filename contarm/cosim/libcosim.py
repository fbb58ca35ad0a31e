"""Run a scene in a second, independent FMI master: libcosim (Open Simulation Platform)
through libcosimpy (PyPI ``libcosimpy``).

Supported: FMU units only, piecewise-constant input signals (constant, step, table), which are
applied with libcosim's override manipulator at their switching times, and the scene's
connections (libcosim's fixed-step algorithm; for open-loop scenes there are none). libcosim
counts time in integer nanoseconds, so the communication step and every switching time must be
whole nanoseconds and whole multiples of the step.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from . import signals as sig
from .units import MasterError, describe_fmu
from .scene import Scene

NS = 1_000_000_000


def _ns(t: float, what: str) -> int:
    n = int(round(t * NS))
    if abs(n - t * NS) > 1e-3:
        raise MasterError(f"{what} = {t} s is not a whole number of nanoseconds")
    return n


def run_libcosim(scene: Scene) -> dict[str, np.ndarray]:
    """{"time": t_1..t_N, var: values after each step} for the scene's recorded outputs."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    step = _ns(scene.step, "step")
    stop = _ns(scene.stop_time, "stop_time")
    if scene.start_time != 0.0 or stop % step:
        raise MasterError(f"{scene.path}: libcosim run needs start_time 0 and a whole number "
                          "of steps")
    ex: Any = CosimExecution.from_step_size(step_size=step)
    idx: dict[str, int] = {}
    tables: dict[str, dict[str, Any]] = {}
    for u in scene.units:
        if u.fmu is None:
            raise MasterError(f"{scene.path}: unit '{u.name}' is not an FMU")
        tables[u.name] = describe_fmu(u.fmu)[1]
        idx[u.name] = ex.add_local_slave(CosimLocalSlave(fmu_path=str(u.fmu),
                                                         instance_name=u.name))
        for k, v in u.parameters.items():
            info = tables[u.name][k]
            if info.type == "Boolean":
                ex.boolean_initial_value(idx[u.name], info.vr, bool(v))
            elif info.type in ("Integer", "Enumeration"):
                ex.integer_initial_value(idx[u.name], info.vr, int(v))
            else:
                ex.real_initial_value(idx[u.name], info.vr, float(v))
    for dst, src in scene.connections.items():
        du, dn = dst.split(".", 1)
        su, sn = src.split(".", 1)
        ex.connect_real_variables(idx[su], tables[su][sn].vr, idx[du], tables[du][dn].vr)

    # input signals: (time [ns], unit, vr, value) events
    events: list[tuple[int, str, int, float]] = []
    for var, s in scene.inputs.items():
        un, name = var.split(".", 1)
        vr = tables[un][name].vr
        if isinstance(s, sig.Constant):
            events.append((0, un, vr, s.level))
        elif isinstance(s, sig.Step):
            events += [(0, un, vr, s.before), (_ns(s.t0, f"{var}.t0"), un, vr, s.after)]
        elif isinstance(s, sig.Table):
            events += [(0, un, vr, s.values[0])] + [
                (_ns(t, f"{var}.times"), un, vr, v) for t, v in zip(s.times, s.values)]
        else:
            raise MasterError(f"{scene.path}: input '{var}': only piecewise-constant signals "
                              "(constant, step, table) run in libcosim here")
    for t, *_ in events:
        if t % step:
            raise MasterError(f"{scene.path}: a switching time {t / NS} s is not on the "
                              "communication grid")
    man: Any = CosimManipulator.create_override()
    ex.add_manipulator(man)
    obs: Any = CosimObserver.create_time_series()
    ex.add_observer(obs)
    outputs = []
    for var in scene.record:
        un, name = var.split(".", 1)
        info = tables[un][name]
        if info.causality == "output" and info.type == "Real":
            obs.start_time_series(idx[un], info.vr, CosimVariableType.REAL)
            outputs.append((var, un, info.vr))

    t_now = 0
    for t in sorted({e[0] for e in events} | {stop}):
        if t > t_now:
            if not ex.simulate_until(t):
                raise MasterError(f"libcosim: simulate_until({t / NS} s) failed")
            t_now = t
        for te, un, vr, v in events:
            if te == t:
                man.slave_real_values(idx[un], [vr], [float(v)])
    n = stop // step
    out: dict[str, np.ndarray] = {}
    for var, un, vr in outputs:
        times, steps_, vals = obs.time_series_real_samples(idx[un], vr, from_step=1,
                                                           sample_count=n)
        if len(vals) != n:
            raise MasterError(f"libcosim returned {len(vals)} samples of {var}, expected {n}")
        out[var] = np.array(vals, dtype=float)
        out["time"] = np.array(times, dtype=float) / NS
    return out
