"""The fixed-step co-simulation master on fmpy's FMU2Slave (``run_fixed_step``).

The schedule, at each communication point t_k (step h, units in scene order):

1. *Resolve* the inputs at t_k: units are visited in a topological order of the direct
   feedthrough graph (an output that depends on an input, from ModelStructure, must be read
   after that input is set); each unit's inputs are set from the signals at t_k and from the
   current outputs of their sources. A loop through direct feedthrough is rejected.
2. Optional first-order input extrapolation, for slaves that declare canInterpolateInputs: the
   derivative of each input is the signal's derivative, or (u_k - u_{k-1})/h_{k-1} for a
   connected input (0 at the first step); set with fmi2SetRealInputDerivatives.
3. If rollback is on, the state of every unit is saved (fmi2GetFMUstate).
4. Jacobi: every unit steps from t_k with the inputs of 1. Gauss-Seidel: units step one after
   the other in scene order; before a unit steps, its inputs fed by *non-feedthrough* outputs of
   units that have already stepped are refreshed to their t_{k+1} values (a feedthrough output
   is not defined at t_{k+1} until its own inputs are, so it keeps its t_k value).
   Delayed Jacobi (the schedule of fmpy's SSP simulator, for comparisons): every unit steps
   with the inputs gathered after the previous step (the outputs at t_k, read after that step,
   and the signals at t_{k-1}); all inputs are 0 in the first step; time advances by addition,
   t_{k+1} = t_k + h, as there.
5. If a unit returns fmi2Discard, every unit is restored to t_k and the step is done as two
   halves (recursively, at most ``MAX_HALVINGS`` times); the record grid is unchanged.

Recorded variables are read at the record points only; between them the master reads only the
outputs that feed connections. An input whose value has not changed since it was last set is
not set again (fewer calls; a slave may also treat every fmi2SetReal of an input as an event).
"""
from __future__ import annotations

import time as _time
from typing import Any, Callable

import numpy as np

from .plan import Plan, check_scene, make_plan, unit_tables
from .python_pid import PythonPIDUnit
from .result import Result
from .scene import Scene
from .units import DiscardError, FMUUnit, MasterError

MAX_HALVINGS = 10


def make_units(scene: Scene) -> list[Any]:
    """Read the units' descriptions, check the scene against them, then instantiate."""
    descs, tables = unit_tables(scene)
    check_scene(scene, tables)
    units: list[Any] = []
    try:
        for spec in scene.units:
            if spec.fmu is not None:
                md, table = descs[spec.name]
                units.append(FMUUnit(spec.name, spec.fmu, md, table))
            else:
                units.append(PythonPIDUnit(spec.name))
    except Exception:
        for u in units:
            u.close()
        raise
    return units


class FixedStepRunner:
    """The schedule of one run (module docstring): input resolution, extrapolation, the
    macro step with its rollback and halvings."""

   
    def __init__(self, scene: Scene, plan: Plan) -> None:
        self.scene = scene
        self.p = plan
        self.last_inputs: list[list[float] | None] = [None] * len(plan.units)
        self.prev_inputs: list[list[float] | None] = [None] * len(plan.units)
        self.prev_h = 0.0
        self.halvings = 0
        self.steps = 0
        self.delayed: list[list[float]] = [[0.0] * len(v) for v in plan.input_vrs]

    def _inputs_of(self, i: int, t: float) -> list[float]:
        p = self.p
        vals = [0.0] * len(p.input_vrs[i])
        for pos, s in p.signals[i]:
            vals[pos] = s.value(t)
        for w in p.wires[i]:
            got = p.units[w.src].get_real(w.src_vrs)
            for pos, v in zip(w.idx, got):
                vals[pos] = v
        return vals

    def resolve(self, t: float) -> None:
        p = self.p
        if self.scene.algorithm == "delayed-jacobi":
            return
        for i in p.resolve_order:
            if p.input_vrs[i]:
                vals = self._inputs_of(i, t)
                if vals != self.last_inputs[i]:      # an unchanged input is not set again
                    p.units[i].set_real(p.input_vrs[i], vals)
                self.last_inputs[i] = vals

    def extrapolate(self, t: float) -> None:
        p = self.p
        for i, u in enumerate(p.units):
            if not u.can_interpolate_inputs or not p.input_vrs[i]:
                continue
            cur = self.last_inputs[i]
            prev = self.prev_inputs[i]
            ders = [0.0] * len(p.input_vrs[i])
            if prev is not None and self.prev_h > 0.0 and cur is not None:
                ders = [(a - b) / self.prev_h for a, b in zip(cur, prev)]
            for pos, s in p.signals[i]:
                ders[pos] = s.derivative(t)
            u.set_input_derivatives(p.input_vrs[i], ders)

    def macro_step(self, t: float, h: float, depth: int = 0) -> None:
        p, scene = self.p, self.scene
        if depth > 0:
            self.resolve(t)
        if scene.extrapolate_inputs:
            self.extrapolate(t)
        if scene.rollback:
            for u in p.units:
                if u.can_get_set_state:
                    u.save_state()
        try:
            if scene.algorithm == "delayed-jacobi":
                for i, u in enumerate(p.units):
                    if p.input_vrs[i]:
                        u.set_real(p.input_vrs[i], self.delayed[i])
                    u.do_step(t, h)
                self.delayed = [self._inputs_of(i, t) for i in range(len(p.units))]
            elif scene.algorithm == "jacobi":
                for u in p.units:
                    u.do_step(t, h)
            else:
                stepped: set[int] = set()
                for i, u in enumerate(p.units):
                    refresh = [w for w in p.wires[i] if w.src in stepped and not w.feedthrough]
                    if refresh:
                        for w in refresh:
                            u.set_real(w.dst_vrs, p.units[w.src].get_real(w.src_vrs))
                    u.do_step(t, h)
                    stepped.add(i)
        except DiscardError as exc:
            if not scene.rollback or depth >= MAX_HALVINGS or \
                    not all(u.can_get_set_state for u in p.units):
                raise MasterError(f"{exc}; no rollback possible (rollback={scene.rollback}, "
                                  f"halvings={depth})") from None
            for u in p.units:
                u.restore_state()
            self.last_inputs = [None] * len(p.units)   # set every input again after a restore
            self.halvings += 1
            self.macro_step(t, h / 2, depth + 1)
            self.macro_step(t + h / 2, h / 2, depth + 1)
            return
        self.steps += 1
        for i in range(len(p.units)):
            self.prev_inputs[i] = self.last_inputs[i]
        self.prev_h = h


def run_fixed_step(scene: Scene, progress: Callable[[float], None] | None = None,
                   units: list[Any] | None = None) -> Result:
    """Run a scene with the fixed-step master; ``units`` may be given (tests inject Python
    units), else they are made from the scene and closed at the end."""
    own = units is None
    if units is None:
        units = make_units(scene)
    try:
        plan = make_plan(scene, units)
        runner = FixedStepRunner(scene, plan)
        specs = {s.name: s for s in scene.units}
        for u in units:
            u.setup(scene.start_time, scene.stop_time if scene.tell_stop_time else None,
                    specs[u.name].parameters)
        runner.resolve(scene.start_time)
        for u in units:
            u.exit_init()
        n = int(round((scene.stop_time - scene.start_time) / scene.step))
        if n < 1 or abs(n * scene.step - (scene.stop_time - scene.start_time)) > \
                1e-9 * scene.stop_time:
            raise MasterError(f"{scene.path}: stop_time - start_time must be a whole number "
                              f"of steps ({scene.step})")
        rec_t: list[float] = []
        rec_v: list[list[float]] = []
        by_unit: dict[int, list[int]] = {}
        for col, (ui, vr) in enumerate(plan.record_vars):
            by_unit.setdefault(ui, []).append(col)

        def record(t: float) -> None:
            row = [0.0] * len(plan.record_vars)
            for ui, cols in by_unit.items():
                vals = units[ui].get_real([plan.record_vars[c][1] for c in cols])
                for c, v in zip(cols, vals):
                    row[c] = v
            rec_t.append(t)
            rec_v.append(row)

        wall0 = _time.perf_counter()
        every = scene.record_every
        tick = max(1, n // 20)
        t = scene.start_time
        for k in range(n):
            # fmpy's SSP simulator advances time by addition; elsewhere t_k = t_0 + k*step
            if scene.algorithm != "delayed-jacobi":
                t = scene.start_time + k * scene.step
            runner.resolve(t)
            if k % every == 0:
                record(t)
            runner.macro_step(t, scene.step)
            if progress is not None and (k + 1) % tick == 0:
                progress((k + 1) / n)
            t = t + scene.step
        t_end = t if scene.algorithm == "delayed-jacobi" else scene.start_time + n * scene.step
        runner.resolve(t_end)
        record(t_end)
        values = np.array(rec_v, dtype=float)
        if not np.all(np.isfinite(values)):
            raise MasterError(f"{scene.path}: a recorded variable is not finite")
        return Result(scene.name, np.array(rec_t), plan.record_names, plan.record_units,
                      values, _time.perf_counter() - wall0, runner.steps, runner.halvings)
    finally:
        if own:
            for u in units:
                u.close()
