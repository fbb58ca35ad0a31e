"""Fixed-step co-simulation master on fmpy's FMU2Slave.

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

import sys
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Protocol, Sequence

import numpy as np

from ..atomic import atomic_path
from ..control.pid import N_CHANNELS, JointPID, PIDParams
from .fmu import FMU, Status
from .scene import Scene, parameter_problem

MAX_HALVINGS = 10
#: inputs that may stay unconnected: they keep their start value (the arm FMUs' external tip
#: load F_tip[1..3], zero unless a scene drives it)
OPTIONAL_INPUTS = ("F_tip",)


class MasterError(RuntimeError):
    """A scene cannot run: bad connection, unknown variable, failing FMU."""


class DiscardError(Exception):
    """A unit returned fmi2Discard for a step."""


@dataclass(frozen=True)
class VarInfo:
    name: str
    vr: int
    type: str                 # "Real", "Integer", "Boolean"
    causality: str            # "input", "output", "parameter", "local", ...
    unit: str                 # SI unit or ""
    feedthrough: bool = False  # an output that depends directly on an input


class Unit(Protocol):
    name: str
    variables: dict[str, VarInfo]
    can_interpolate_inputs: bool
    can_get_set_state: bool

    def setup(self, start: float, stop: float | None, parameters: dict[str, float | int | bool]
              ) -> None: ...
    def exit_init(self) -> None: ...
    def set_real(self, vrs: Sequence[int], values: Sequence[float]) -> None: ...
    def get_real(self, vrs: Sequence[int]) -> list[float]: ...
    def set_input_derivatives(self, vrs: Sequence[int], values: Sequence[float]) -> None: ...
    def do_step(self, t: float, h: float) -> None: ...       # raises DiscardError
    def save_state(self) -> None: ...
    def restore_state(self) -> None: ...
    def close(self) -> None: ...


# --------------------------------------------------------------------------------------------
# FMU units


def describe_fmu(path: Path) -> tuple[Any, dict[str, VarInfo]]:
    """fmpy's model description and our variable table of an FMU file."""
    from fmpy import read_model_description

    md = read_model_description(str(path))
    if md.coSimulation is None:
        raise MasterError(f"{path}: the FMU has no co-simulation interface")
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    ft: set[str] = set()
    for u in md.outputs:
        deps = u.dependencies
        if deps is None:
            if inputs:
                ft.add(u.variable.name)
        elif any(d.name in inputs for d in deps):
            ft.add(u.variable.name)
    table: dict[str, VarInfo] = {}
    for v in md.modelVariables:
        unit = v.unit or (v.declaredType.unit if v.declaredType is not None else None) or ""
        table[v.name] = VarInfo(v.name, v.valueReference, v.type, v.causality, unit,
                                v.name in ft)
    return md, table


class FMUUnit:
    """An FMU co-simulation slave (contarm.cosim.fmu.FMU) behind the Unit interface: a
    failing call raises MasterError, an fmi2Discard of doStep raises DiscardError."""

    def __init__(self, name: str, path: Path, md: Any, variables: dict[str, VarInfo],
                 echo: bool = True) -> None:
        self.name = name
        self.path = path
        self.md = md
        self.variables = variables
        # echo: the FMU's messages go to stdout as with fmpy's default logger (a sweep keeps
        # them in fmu.log only, and reports the last one of a failed run)
        self.fmu = FMU(path, name, echo=echo)
        self.can_interpolate_inputs = self.fmu.can_interpolate_inputs
        self.can_get_set_state = self.fmu.can_get_set_state

    def _check(self, status: Status, what: str) -> None:
        if status and status.failed:          # Status.OK is 0: one test on the hot path
            last = f": {self.fmu.log[-1]}" if self.fmu.log else ""
            raise MasterError(f"{self.name}: {what} returned {status.fmi_name}{last}")

    def setup(self, start: float, stop: float | None, parameters: dict[str, float | int | bool]
              ) -> None:
        self._check(self.fmu.setup_experiment(start, stop), "fmi2SetupExperiment")
        self._check(self.fmu.set(parameters), "setting the parameters")
        self._check(self.fmu.enter_initialization(), "fmi2EnterInitializationMode")

    def exit_init(self) -> None:
        self._check(self.fmu.exit_initialization(), "fmi2ExitInitializationMode")

    def set_real(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        self._check(self.fmu.set_real(vrs, values), "fmi2SetReal")

    def get_real(self, vrs: Sequence[int]) -> list[float]:
        return self.fmu.get_real(vrs)

    def set_input_derivatives(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        self._check(self.fmu.set_input_derivatives(vrs, values),
                    "fmi2SetRealInputDerivatives")

    def do_step(self, t: float, h: float) -> None:
        st = self.fmu.do_step(h, t)
        if st:
            if st == Status.DISCARD:
                raise DiscardError(f"{self.name}: fmi2DoStep(t={t}, h={h}) returned "
                                   "fmi2Discard")
            self._check(st, f"fmi2DoStep(t={t}, h={h})")

    def save_state(self) -> None:
        self._check(self.fmu.save(), "fmi2GetFMUstate")

    def restore_state(self) -> None:
        self._check(self.fmu.restore(), "fmi2SetFMUstate")

    def reset(self) -> None:
        """fmi2Reset, so that the instance can run the next scene (its log cleared)."""
        self._check(self.fmu.reset(), "fmi2Reset")

    def close(self) -> None:
        self.fmu.close()


# --------------------------------------------------------------------------------------------
# The Python twin of the JointPID FMU

PID_VARIABLES: dict[str, VarInfo] = {}
for _i in range(N_CHANNELS):
    PID_VARIABLES[f"r[{_i + 1}]"] = VarInfo(f"r[{_i + 1}]", 1 + _i, "Real", "input", "m")
    PID_VARIABLES[f"y[{_i + 1}]"] = VarInfo(f"y[{_i + 1}]", 4 + _i, "Real", "input", "m")
    PID_VARIABLES[f"u[{_i + 1}]"] = VarInfo(f"u[{_i + 1}]", 7 + _i, "Real", "output", "N", True)
    # the measured rate: an input of the FMU for its continuous law, unused by the sampled one
    PID_VARIABLES[f"ydot[{_i + 1}]"] = VarInfo(f"ydot[{_i + 1}]", 17 + _i, "Real", "input", "m/s")


class PythonPIDUnit:
    """contarm.control.pid.JointPID behind the Unit interface (value references 1..9 as the FMU)."""

    can_interpolate_inputs = False
    can_get_set_state = True

    def __init__(self, name: str) -> None:
        self.name = name
        self.variables = dict(PID_VARIABLES)
        self.pid = JointPID()
        self._saved: tuple[Any, ...] | None = None
        self._t = 0.0

    def setup(self, start: float, stop: float | None, parameters: dict[str, float | int | bool]
              ) -> None:
        self.pid = JointPID(PIDParams(**parameters))  # type: ignore[arg-type]
        self._t = start

    def exit_init(self) -> None:
        pass

    def set_real(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        r, y = list(self.pid.r), list(self.pid.y)
        for vr, v in zip(vrs, values):
            if 1 <= vr <= 3:
                r[vr - 1] = v
            elif 4 <= vr <= 6:
                y[vr - 4] = v
            elif 17 <= vr <= 19:
                pass                    # ydot: the sampled law does not read it
            else:
                raise MasterError(f"{self.name}: value reference {vr} is not an input")
        self.pid.set_inputs(r, y)

    def get_real(self, vrs: Sequence[int]) -> list[float]:
        u = self.pid.outputs()
        vals = {**{1 + i: self.pid.r[i] for i in range(3)}, **{17 + i: 0.0 for i in range(3)},
                **{4 + i: self.pid.y[i] for i in range(3)}, **{7 + i: u[i] for i in range(3)}}
        return [vals[vr] for vr in vrs]

    def set_input_derivatives(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        raise MasterError(f"{self.name}: cannot interpolate inputs")

    def do_step(self, t: float, h: float) -> None:
        if abs(t - self._t) > 1e-9 * max(1.0, abs(t)):
            raise MasterError(f"{self.name}: step at t={t}, but the unit is at {self._t}")
        self.pid.do_step(h)
        self._t = t + h

    def save_state(self) -> None:
        p = self.pid
        self._saved = (list(p.r), list(p.y), list(p.integral), list(p.v_prev), list(p.x_filt),
                       p.h_prev, p.started, p.time, self._t)

    def restore_state(self) -> None:
        assert self._saved is not None
        p = self.pid
        r, y, i, v, x, p.h_prev, p.started, p.time, self._t = self._saved
        p.r, p.y, p.integral, p.v_prev, p.x_filt = list(r), list(y), list(i), list(v), list(x)

    def close(self) -> None:
        pass


# --------------------------------------------------------------------------------------------
# Checks and schedule


@dataclass
class _Wire:
    """The inputs of one unit fed from one source unit (one getReal, one setReal)."""

    src: int
    src_vrs: list[int]
    dst_vrs: list[int]
    feedthrough: bool          # some source output depends directly on the source's inputs
    idx: list[int] = field(default_factory=list)   # positions in the destination's inputs


@dataclass
class _Plan:
    units: list[Any]
    input_vrs: list[list[int]]                   # per unit: all its driven inputs, in order
    signals: list[list[tuple[int, Any]]]         # per unit: (position, signal)
    wires: list[list[_Wire]]                     # per unit: its incoming wires
    resolve_order: list[int]
    record_vars: list[tuple[int, int]]           # (unit index, vr)
    record_names: list[str]
    record_units: list[str]


def _split(var: str) -> tuple[str, str]:
    unit, name = var.split(".", 1)
    return unit, name


def check_scene(scene: Scene, tables: dict[str, dict[str, VarInfo]]) -> None:
    """Check every name against the units' variable tables (before anything is instantiated)."""
    where = f"{scene.path}"

    def lookup(var: str, role: str) -> VarInfo:
        unit, name = _split(var)
        table = tables[unit]
        if name not in table:
            raise MasterError(f"{where}: {role} '{var}': unit '{unit}' has no variable '{name}'")
        return table[name]

    for spec in scene.units:
        table = tables[spec.name]
        for k in spec.parameters:
            if k not in table:
                raise MasterError(f"{where}: units.{spec.name}.parameters.{k}: unit "
                                  f"'{spec.name}' has no variable '{k}'")
            info = table[k]
            if info.causality != "parameter":
                raise MasterError(f"{where}: units.{spec.name}.parameters.{k}: '{k}' has "
                                  f"causality '{info.causality}', expected 'parameter'")
            why = parameter_problem(spec.parameters[k], info.type)
            if why is not None:
                raise MasterError(f"{where}: units.{spec.name}.parameters.{k}: expected {why}, "
                                  f"got {spec.parameters[k]!r}")
    for dst, sig_ in scene.inputs.items():
        info = lookup(dst, "input signal")
        if info.causality != "input" or info.type != "Real":
            raise MasterError(f"{where}: input signal '{dst}': causality mismatch: '{dst}' is "
                              f"a {info.type} {info.causality}, expected a Real input")
    for dst, src in scene.connections.items():
        di = lookup(dst, "connection to")
        si = lookup(src, f"connection '{dst}' = ")
        if di.causality != "input":
            raise MasterError(f"{where}: connection '{dst}' = '{src}': causality mismatch: "
                              f"'{dst}' is {di.causality}, expected an input")
        if si.causality != "output":
            raise MasterError(f"{where}: connection '{dst}' = '{src}': causality mismatch: "
                              f"'{src}' is {si.causality}, expected an output")
        if di.type != "Real" or si.type != "Real":
            raise MasterError(f"{where}: connection '{dst}' = '{src}': only Real variables "
                              "can be connected")
        if _split(dst)[0] == _split(src)[0]:
            raise MasterError(f"{where}: connection '{dst}' = '{src}' connects a unit to itself")
    for spec in scene.units:
        for name, info in tables[spec.name].items():
            full = f"{spec.name}.{name}"
            if info.causality == "input" and full not in scene.inputs \
                    and full not in scene.connections \
                    and name.partition("[")[0] not in OPTIONAL_INPUTS:
                raise MasterError(f"{where}: unconnected input '{full}': give it a signal in "
                                  "[inputs] or a source in [connections]")
    for var in scene.record:
        lookup(var, "recorded variable")


def _plan(scene: Scene, units: list[Any]) -> _Plan:
    index = {u.name: i for i, u in enumerate(units)}
    input_vrs: list[list[int]] = [[] for _ in units]
    signals: list[list[tuple[int, Any]]] = [[] for _ in units]
    wires: list[list[_Wire]] = [[] for _ in units]
    for dst, s in scene.inputs.items():
        un, name = _split(dst)
        i = index[un]
        signals[i].append((len(input_vrs[i]), s))
        input_vrs[i].append(units[i].variables[name].vr)
    for dst, src in scene.connections.items():
        un, name = _split(dst)
        sn, sname = _split(src)
        i, j = index[un], index[sn]
        sinfo = units[j].variables[sname]
        w = next((w for w in wires[i] if w.src == j), None)
        if w is None:
            w = _Wire(src=j, src_vrs=[], dst_vrs=[], feedthrough=False)
            wires[i].append(w)
        w.src_vrs.append(sinfo.vr)
        w.dst_vrs.append(units[i].variables[name].vr)
        w.feedthrough = w.feedthrough or sinfo.feedthrough
        w.idx.append(len(input_vrs[i]))
        input_vrs[i].append(units[i].variables[name].vr)
    # topological order of the feedthrough graph (Kahn; ties in scene order)
    deps = {i: {w.src for w in wires[i] if w.feedthrough} for i in range(len(units))}
    order: list[int] = []
    while len(order) < len(units):
        ready = [i for i in range(len(units)) if i not in order and deps[i] <= set(order)]
        if not ready:
            loop = [units[i].name for i in range(len(units)) if i not in order]
            raise MasterError(f"{scene.path}: algebraic loop through direct feedthrough "
                              f"between units {', '.join(loop)}")
        order.append(ready[0])
    rec_vars, rec_units = [], []
    for var in scene.record:
        un, name = _split(var)
        info = units[index[un]].variables[name]
        rec_vars.append((index[un], info.vr))
        rec_units.append(info.unit)
    return _Plan(units, input_vrs, signals, wires, order, rec_vars, list(scene.record),
                 rec_units)


# --------------------------------------------------------------------------------------------
# Running


@dataclass
class Result:
    scene: str
    time: np.ndarray
    names: list[str]
    units: list[str]
    values: np.ndarray                       # (n_times, n_names)
    wall_time: float
    steps: int                               # communication steps (monolithic: CVODE's steps)
    halvings: int
    events: int = 0                          # monolithic: state and time events
    rhs_evals: int = 0                       # monolithic: right-hand sides of the whole system
    cpu_time: float = 0.0                    # monolithic: the loop's thread CPU time [s]
    event_times: np.ndarray | None = None    # monolithic: when, and the recorded variables
    event_values: np.ndarray | None = None   # there (before the restart)

    def column(self, name: str) -> np.ndarray:
        return self.values[:, self.names.index(name)]

    def write_csv(self, path: Path) -> Path:
        """time and the recorded variables; the header gives each unit in brackets."""
        head = ["time [s]"] + [f"{n} [{u}]" if u else n for n, u in zip(self.names, self.units)]
        data = np.column_stack([self.time, self.values])
        with atomic_path(path) as tmp:      # never a cut-short CSV (Ctrl-C, a full disk)
            np.savetxt(tmp, data, delimiter=",", header=",".join(head), comments="",
                       fmt="%.15g")
        return path


def unit_tables(scene: Scene, describe: Callable[[Path], tuple[Any, dict[str, VarInfo]]]
                = describe_fmu) -> tuple[dict[str, tuple[Any, dict[str, VarInfo]]],
                                         dict[str, dict[str, VarInfo]]]:
    """(FMU unit -> (model description, variable table), every unit -> its variable table)
    of a scene; ``describe`` reads an FMU file (a sweep passes one that caches)."""
    descs: dict[str, tuple[Any, dict[str, VarInfo]]] = {}
    tables: dict[str, dict[str, VarInfo]] = {}
    for spec in scene.units:
        if spec.fmu is not None:
            descs[spec.name] = describe(spec.fmu)
            tables[spec.name] = descs[spec.name][1]
        else:
            tables[spec.name] = dict(PID_VARIABLES)
            for k, default in PIDParams().__dict__.items():
                tables[spec.name][k] = VarInfo(k, -1, "Boolean" if isinstance(default, bool)
                                               else "Real", "parameter", "")
    return descs, tables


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


class _Runner:
    def __init__(self, scene: Scene, plan: _Plan) -> None:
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


def run_scene(scene: Scene, progress: Callable[[float], None] | None = None,
              units: list[Any] | None = None) -> Result:
    """Run a scene; ``units`` may be given (tests inject Python units)."""
    if scene.algorithm == "monolithic":
        from .monolithic import run_monolithic

        if units is not None:
            raise MasterError("the monolithic master makes its own (model-exchange) units")
        return run_monolithic(scene, progress)
    own = units is None
    if units is None:
        units = make_units(scene)
    try:
        plan = _plan(scene, units)
        runner = _Runner(scene, plan)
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


def print_progress(label: str) -> Callable[[float], None]:
    """A progress callback that writes '  label  45 %' to stderr."""
    def cb(frac: float) -> None:
        sys.stderr.write(f"\r  {label}: {100 * frac:5.1f} %")
        if frac >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()
    return cb
