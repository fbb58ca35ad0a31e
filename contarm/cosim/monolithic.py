"""The monolithic master (``algorithm = "monolithic"`` in a scene): every unit is an FMI 2.0
Model Exchange FMU, and the continuous states of all of them are integrated as one ODE by one
implicit solver, CVODE (BDF, Newton, dense difference-quotient Jacobian), the SUNDIALS build
that fmpy bundles (``fmpy.sundials``; docs/choices.md says why this one).

At each right-hand side f(t, x):

1. every unit gets the time and its slice of x (fmi2SetTime, fmi2SetContinuousStates);
2. the inputs are resolved in the feedthrough order of the co-simulation master
   (``plan.make_plan``): a unit's inputs are set from the signals at t and from the outputs of
   their sources, and a source whose outputs depend on its inputs is resolved before it;
3. every unit gives its derivatives (fmi2GetDerivatives); an fmi2Discard (the arm outside
   its model) makes CVODE retry a smaller step.

Events. *State events*: the event indicators of all units are CVODE's root functions; at a
root the units pass through event mode (fmi2EnterEventMode, fmi2NewDiscreteStates until no
unit asks for more, fmi2EnterContinuousTimeMode) and CVODE restarts there, so that no step
straddles a switch of a right-hand side. *Time events*: the times where an input signal jumps
or kinks (a step, the ends of a ramp, a table's times) are stop times of CVODE, handled the
same way, with the signal's new (right-continuous) value from then on.

The scene's ``step`` is the output grid (times t0 + k step, every ``record_every``-th
recorded); it does not limit CVODE's steps. ``rtol`` and ``atol`` (scene keys) are CVODE's
tolerances; the absolute tolerance of each state is ``atol`` times its nominal value
(fmi2GetNominalsOfContinuousStates).
"""
from __future__ import annotations

import ctypes
import math
import os
import time as _time
from ctypes import POINTER, byref, c_double, c_int, c_long, c_size_t, c_uint, c_void_p
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from . import signals as sig
from .fmu import FMU
from .plan import Plan, check_scene, make_plan, unit_tables
from .result import Result
from .units import MasterError, VarInfo
from .scene import Scene
from .signal_source import fmu_parameters

DEFAULT_RTOL = 1e-8
DEFAULT_ATOL = 1e-8      # times each state's nominal value
MAX_EVENTS = 10000       # state and time events in one run (a chattering switch ends there)
MAX_STEPS = 500000       # CVODE steps between two output points
CV_ONE_STEP = 2          # CVode's task: one internal step


def breakpoints(s: Any, start: float, stop: float) -> list[float]:
    """The times in (start, stop) where signal s jumps or kinks (time events)."""
    if isinstance(s, sig.Step):
        ts = [s.t0]
    elif isinstance(s, sig.Ramp):
        ts = [s.t0, s.t1]
    elif isinstance(s, sig.Table):
        ts = list(s.times)
    else:
        ts = []
    return [t for t in ts if start < t < stop and math.isfinite(t)]


class MEUnit:
    """A Model Exchange FMU instance with raw calls on preallocated arrays (the right-hand
    side is the inner loop: no fmpy wrapper per call)."""

    def __init__(self, name: str, path: Path, md: Any, variables: dict[str, VarInfo]) -> None:
        if md.modelExchange is None:
            raise MasterError(f"{path}: the FMU has no model-exchange interface (the "
                              "monolithic master needs one)")
        self.name = name
        self.variables = variables
        self.fmu = FMU(path, name, echo=True, model_exchange=True)
        self.nx = int(md.numberOfContinuousStates)
        self.nz = int(md.numberOfEventIndicators)
        dll = self.fmu.slave.dll
        comp = ctypes.cast(self.fmu.slave.component, c_void_p).value  # a plain int: faster
        if comp is None:
            raise MasterError(f"{path}: fmi2Instantiate failed: {self.fmu.log[-1:]}")
        self.comp: int = comp

        def raw(fn: str, *argtypes: Any) -> Any:
            f = getattr(dll, fn)
            f.argtypes, f.restype = [c_void_p, *argtypes], c_int
            return f
        self._set_time = raw("fmi2SetTime", c_double)
        self._set_x = raw("fmi2SetContinuousStates", c_void_p, c_size_t)
        self._get_x = raw("fmi2GetContinuousStates", c_void_p, c_size_t)
        self._get_dx = raw("fmi2GetDerivatives", c_void_p, c_size_t)
        self._get_z = raw("fmi2GetEventIndicators", c_void_p, c_size_t)
        self._get_nom = raw("fmi2GetNominalsOfContinuousStates", c_void_p, c_size_t)
        self._get_real = raw("fmi2GetReal", c_void_p, c_size_t, c_void_p)
        self._set_real = raw("fmi2SetReal", c_void_p, c_size_t, c_void_p)
        self._enter_event = raw("fmi2EnterEventMode")
        self._new_discrete = raw("fmi2NewDiscreteStates", c_void_p)
        self._enter_ct = raw("fmi2EnterContinuousTimeMode")

    def check(self, status: int, what: str) -> None:
        if status >= 2:
            last = f": {self.fmu.log[-1]}" if self.fmu.log else ""
            raise MasterError(f"{self.name}: {what} returned status {status}{last}")

    # the Unit interface of plan.make_plan / check_scene
    def get_real(self, vrs: Sequence[int]) -> list[float]:
        vr = (c_uint * len(vrs))(*vrs)
        out = (c_double * len(vrs))()
        self.check(self._get_real(self.comp, vr, len(vrs), out), "fmi2GetReal")
        return list(out)

    def set_real(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        vr = (c_uint * len(vrs))(*vrs)
        val = (c_double * len(vrs))(*values)
        self.check(self._set_real(self.comp, vr, len(vrs), val), "fmi2SetReal")

    def setup(self, start: float, stop: float, rtol: float,
              parameters: dict[str, float | int | bool]) -> None:
        f = self.fmu
        for st, what in ((f.setup_experiment(start, stop, rtol), "fmi2SetupExperiment"),
                         (f.set(parameters), "setting the parameters"),
                         (f.enter_initialization(), "fmi2EnterInitializationMode")):
            if st.failed:
                self.check(int(st), what)

    def close(self) -> None:
        self.fmu.close()


class _Wiring:
    """The inputs of one unit as one preallocated fmi2SetReal: signals, and the sources'
    fmi2GetReal writing straight into its value array where their inputs are consecutive."""

    def __init__(self, unit: MEUnit, vrs: list[int], signals: list[tuple[int, Any]],
                 wires: list[Any], units: list[MEUnit]) -> None:
        self.unit = unit
        self.n = len(vrs)
        self._vr = (c_uint * self.n)(*vrs)
        self.val = (c_double * self.n)()
        self.vr, base = ctypes.addressof(self._vr), ctypes.addressof(self.val)
        self.val_addr = base
        self.signals = [(pos, s) for pos, s in signals if not isinstance(s, sig.Constant)]
        for pos, s in signals:
            if isinstance(s, sig.Constant):
                self.val[pos] = s.value(0.0)          # set once, with every fmi2SetReal
        self.direct: list[tuple[Any, int, int, int, int]] = []
        self.copied: list[tuple[Any, int, int, int, Any, list[int]]] = []
        self._keep: list[Any] = []
        for w in wires:
            src = units[w.src]
            n = len(w.src_vrs)
            vr = (c_uint * n)(*w.src_vrs)
            self._keep.append(vr)
            if w.idx == list(range(w.idx[0], w.idx[0] + n)):
                self.direct.append((src._get_real, src.comp, ctypes.addressof(vr), n,
                                    base + 8 * w.idx[0]))
            else:
                self.copied.append((src._get_real, src.comp, ctypes.addressof(vr), n,
                                    (c_double * n)(), w.idx))
        self.set = (unit._set_real, unit.comp)

    def apply(self, t: float) -> int:
        """Sets the inputs at t; nonzero if a call did not return fmi2OK (the worst status
        or more)."""
        st = 0
        val = self.val
        for pos, s in self.signals:
            val[pos] = s.value(t)
        for get, comp, vr, n, addr in self.direct:
            st |= get(comp, vr, n, addr)
        for get, comp, vr, n, buf, idx in self.copied:
            st |= get(comp, vr, n, buf)
            for k, pos in enumerate(idx):
                val[pos] = buf[k]
        if self.n:
            set_real, comp = self.set
            st |= set_real(comp, self.vr, self.n, self.val_addr)
        return st


def _mono_library() -> Any:
    """build/lib/libcontarm_mono.so (fmu_src/mono/: the right-hand side in C), or None."""
    from .. import paths
    try:
        path = paths.build_dir() / "lib" / "libcontarm_mono.so"
    except Exception:
        return None
    if os.environ.get("CONTARM_MONO_PYTHON") == "1" or not path.exists():
        return None
    lib = ctypes.CDLL(str(path))
    lib.mono_new.argtypes, lib.mono_new.restype = [c_size_t, c_void_p], c_void_p
    lib.mono_free.argtypes, lib.mono_free.restype = [c_void_p], None
    lib.mono_set_unit.argtypes = [c_void_p, c_size_t, c_void_p, c_void_p, c_size_t, c_size_t,
                                  c_size_t, c_void_p]
    lib.mono_add_wire.argtypes = [c_void_p, c_size_t, c_size_t, c_size_t, c_size_t, c_void_p]
    lib.mono_add_signal.argtypes = [c_void_p, c_size_t, c_size_t, c_size_t, c_void_p, c_void_p]
    lib.mono_set_order.argtypes = [c_void_p, c_void_p]
    lib.mono_load.argtypes = [c_void_p, c_double, c_void_p]
    lib.mono_last_status.argtypes = [c_void_p]
    return lib


def _c_signal(s: Any) -> dict[str, float | int | bool] | None:
    """The Signal FMU's parameters of a signal, which mono_system.c evaluates with the Signal
    FMU's law (signal_law.c); None for a signal with no such form."""
    try:
        return fmu_parameters(s)
    except MasterError:
        return None


class _CSystem:
    """The same system built in C (mono_system.h): CVODE calls mono_rhs and mono_roots."""

    def __init__(self, lib: Any, units: list[MEUnit], plan: Any, array_of: int) -> None:
        self.lib = lib
        self.ptr = lib.mono_new(len(units), array_of)
        if not self.ptr:
            raise MasterError("mono_new: out of memory")
        keep: list[Any] = []
        for k, u in enumerate(units):
            dll = u.fmu.slave.dll
            names = ("fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives",
                     "fmi2GetEventIndicators", "fmi2GetReal", "fmi2SetReal")
            fns = (c_void_p * 6)(*[ctypes.cast(getattr(dll, n), c_void_p).value for n in names])
            vrs = (c_uint * max(1, len(plan.input_vrs[k])))(*plan.input_vrs[k])
            keep += [fns, vrs]
            self._ok(lib.mono_set_unit(self.ptr, k, fns, u.comp, u.nx, u.nz,
                                       len(plan.input_vrs[k]), vrs), "mono_set_unit")
            for w in plan.wires[k]:
                src_vr = (c_uint * len(w.src_vrs))(*w.src_vrs)
                self._ok(lib.mono_add_wire(self.ptr, k, w.idx[0], w.src, len(w.src_vrs),
                                           src_vr), "mono_add_wire")
            for pos, s in plan.signals[k]:
                par = _c_signal(s)
                assert par is not None             # usable(plan) said so
                par_names = (ctypes.c_char_p * len(par))(*[n.encode() for n in par])
                values = (c_double * len(par))(*[float(v) for v in par.values()])
                self._ok(lib.mono_add_signal(self.ptr, k, pos, len(par), par_names, values),
                         "mono_add_signal")
        self._ok(lib.mono_set_order(self.ptr, (c_size_t * len(units))(*plan.resolve_order)),
                 "mono_set_order")
        self.rhs = ctypes.cast(lib.mono_rhs, c_void_p).value
        self.roots = ctypes.cast(lib.mono_roots, c_void_p).value

    @staticmethod
    def usable(plan: Any) -> bool:
        """Every signal of a kind it evaluates, every wire onto consecutive inputs."""
        return all(_c_signal(s) is not None for sigs in plan.signals for _, s in sigs) and \
            all(w.idx == list(range(w.idx[0], w.idx[0] + len(w.idx)))
                for ws in plan.wires for w in ws)

    def _ok(self, rc: int, what: str) -> None:
        if rc != 0:
            raise MasterError(f"{what} failed")

    def load(self, t: float, pa: int) -> int:
        return int(self.lib.mono_load(self.ptr, t, pa))

    def close(self) -> None:
        if self.ptr:
            self.lib.mono_free(self.ptr)
            self.ptr = None


def bind_free(f: Any) -> Any:
    """A SUNDIALS destructor taking one pointer."""
    f.argtypes, f.restype = [c_void_p], None
    return f


class _CVode:
    """The ctypes handles of fmpy's bundled SUNDIALS 7 that this master uses."""

    def __init__(self) -> None:
        from fmpy.sundials import cvode, libraries, sundials_context, sundials_types

        self.cv = cvode
        lib = libraries.sundials_cvode
        self.ctx_mod, self.types = sundials_context, sundials_types

        def bind(name: str, argtypes: list[Any], restype: Any = c_int) -> Any:
            # lib[name] is a function object of our own: getattr(lib, name) is the one that
            # fmpy's sundials module has already typed, and retyping it would break fmpy's own
            # model-exchange solver in the same process
            f = lib[name]
            f.argtypes, f.restype = argtypes, restype
            return f
        self.set_stop_time = bind("CVodeSetStopTime", [c_void_p, c_double])
        self.clear_stop_time = bind("CVodeClearStopTime", [c_void_p])
        self.num_steps = bind("CVodeGetNumSteps", [c_void_p, POINTER(c_long)])
        self.num_rhs = bind("CVodeGetNumRhsEvals", [c_void_p, POINTER(c_long)])
        self.num_lin_rhs = bind("CVodeGetNumLinRhsEvals", [c_void_p, POINTER(c_long)])

        self.get_dky = bind("CVodeGetDky", [c_void_p, c_double, c_int, c_void_p])
        self.set_user_data = bind("CVodeSetUserData", [c_void_p, c_void_p])
        # the callbacks take their vectors as plain addresses (no ctypes objects per call)
        self.rhs_type = ctypes.CFUNCTYPE(c_int, c_double, c_void_p, c_void_p, c_void_p)
        self.root_type = self.rhs_type
        self.init = bind("CVodeInit", [c_void_p, self.rhs_type, c_double, c_void_p])
        self.root_init = bind("CVodeRootInit", [c_void_p, c_int, self.root_type])
        core = libraries.sundials_core
        self.n_vdestroy, self.sunmat_destroy, self.sunlinsol_free, self.context_free = (
            bind_free(core[name]) for name in
            ("N_VDestroy", "SUNMatDestroy", "SUNLinSolFree", "SUNContext_Free"))
        nv = libraries.sundials_nvecserial
        self.data = nv["N_VGetArrayPointer_Serial"]
        self.data.argtypes, self.data.restype = [c_void_p], c_void_p


class CVodeSolver:
    """Owns the SUNDIALS objects of one run: the context, the state, output and tolerance
    vectors, CVODE's memory, the dense matrix and its linear solver. ``close`` (or leaving the
    ``with`` block, also after an error) frees each one that was made, in reverse order."""

    def __init__(self, cv: _CVode, nx: int) -> None:
        from fmpy.sundials import SUN_COMM_NULL, N_VNew_Serial, SUNContext, SUNContext_Create

        self.cv, self.nx = cv, nx
        self.mem: Any = None
        self.matrix: Any = None
        self.linear_solver: Any = None
        self.vectors: list[Any] = []
        self.context: Any = SUNContext()
        if SUNContext_Create(SUN_COMM_NULL, byref(self.context)) != 0:
            self.context = None
            raise MasterError("SUNContext_Create failed")
        try:
            self.vectors = [N_VNew_Serial(nx, self.context) for _ in range(3)]
        except BaseException:
            self.close()
            raise
        self.y, self.yout, self.abstol = self.vectors

    def create_bdf(self) -> Any:
        """CVODE's memory for BDF (Newton iteration is its default)."""
        self.mem = self.cv.cv.CVodeCreate(self.cv.cv.CV_BDF, self.context)
        if not self.mem:
            raise MasterError("CVodeCreate failed")
        return self.mem

    def attach_dense_solver(self) -> int:
        """A dense matrix and linear solver (difference-quotient Jacobian) on the memory."""
        from fmpy.sundials import CVodeSetLinearSolver, SUNDenseMatrix, SUNLinSol_Dense

        self.matrix = SUNDenseMatrix(self.nx, self.nx, self.context)
        self.linear_solver = SUNLinSol_Dense(self.y, self.matrix, self.context)
        return int(CVodeSetLinearSolver(self.mem, self.linear_solver, self.matrix))

    def close(self) -> None:
        cv = self.cv
        if self.linear_solver is not None:
            cv.sunlinsol_free(self.linear_solver)
            self.linear_solver = None
        if self.matrix is not None:
            cv.sunmat_destroy(self.matrix)
            self.matrix = None
        if self.mem is not None:
            cv.cv.CVodeFree(byref(c_void_p(self.mem)))
            self.mem = None
        for v in reversed(self.vectors):
            cv.n_vdestroy(v)
        self.vectors = []
        if self.context is not None:
            cv.context_free(ctypes.addressof(self.context))
            self.context = None

    def __enter__(self) -> CVodeSolver:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class _System:
    """The units' states as one vector: loading a state into the units (time, states,
    inputs resolved), the right-hand side and the root functions for CVODE, the record."""

    def __init__(self, units: list[MEUnit], order: list[_Wiring], plan: Any,
                 data: Callable[[Any], int]) -> None:
        self.units, self.order, self.data = units, order, data
        self.failure: list[str] = []
        off = zoff = 0
        self.x_parts: list[tuple[Any, Any, int, int, Any]] = []   # set_time, set_x, comp, ..
        self.dx_parts: list[tuple[Any, int, int, int]] = []
        self.z_parts: list[tuple[Any, int, int, int]] = []
        for u in units:
            self.x_parts.append((u._set_time, u._set_x, u.comp, 8 * off, u.nx))
            self.dx_parts.append((u._get_dx, u.comp, 8 * off, u.nx))
            if u.nz:
                self.z_parts.append((u._get_z, u.comp, 8 * zoff, u.nz))
            off, zoff = off + u.nx, zoff + u.nz
        self.nx, self.nz = off, zoff
        self.offsets = [p[3] for p in self.x_parts]
        # the record: per unit one fmi2GetReal into a preallocated array
        self.rec_n = len(plan.record_vars)
        self.rec_parts = []
        for ui in sorted({ui for ui, _ in plan.record_vars}):
            cols = [c for c, (uj, _) in enumerate(plan.record_vars) if uj == ui]
            vrs = [plan.record_vars[c][1] for c in cols]
            self.rec_parts.append((units[ui]._get_real, units[ui].comp,
                                   (c_uint * len(vrs))(*vrs), len(vrs),
                                   (c_double * len(vrs))(), cols))
        self.rec_t: list[float] = []
        self.rec_v: list[list[float]] = []

    def load(self, t: float, pa: int) -> int:
        """Time t and states at address pa into every unit, then the inputs resolved
        (mono_load when the C system is there);
        0, or nonzero if a call did not return fmi2OK (statuses or-ed: 2 is fmi2Discard)."""
        st = 0
        for set_time, set_x, comp, off, n in self.x_parts:
            st |= set_time(comp, t)
            st |= set_x(comp, pa + off, n)
        for w in self.order:
            st |= w.apply(t)
        return st

    def rhs(self, t: float, yv: Any, ydot: Any, _: Any) -> int:
        st = self.load(t, self.data(yv))
        pd = self.data(ydot)
        for get_dx, comp, off, n in self.dx_parts:
            st |= get_dx(comp, pd + off, n)
        if st <= 1:
            return 0
        if st == 2:
            return 1                    # fmi2Discard (the arm outside its model): a smaller step
        self.failure.append(f"at t = {t}: a unit returned fmi2Error or fmi2Fatal")
        return -1

    def roots(self, t: float, yv: Any, gout: Any, _: Any) -> int:
        st = self.load(t, self.data(yv))
        ga = gout
        for get_z, comp, off, n in self.z_parts:
            st |= get_z(comp, ga + off, n)
        if st <= 1:
            return 0
        self.failure.append(f"at t = {t}: the event indicators failed")
        return -1

    def values(self, t: float, pa: int) -> list[float]:
        """The recorded variables at (t, states at pa)."""
        if self.load(t, pa) > 1:
            raise MasterError(f"t = {t}: the units refused the state to record")
        row = [0.0] * self.rec_n
        for get, comp, vr, n, buf, cols in self.rec_parts:
            if get(comp, vr, n, buf) > 1:
                raise MasterError(f"t = {t}: fmi2GetReal of recorded variables failed")
            for k, col in enumerate(cols):
                row[col] = buf[k]
        return row

    def record(self, t: float, pa: int) -> None:
        self.rec_v.append(self.values(t, pa))
        self.rec_t.append(t)


def run_monolithic(scene: Scene, progress: Callable[[float], None] | None = None) -> Result:
    """Run a scene with the monolithic master (see the module docstring)."""
    if any(u.fmu is None for u in scene.units):
        raise MasterError(f"{scene.path}: the monolithic master runs FMUs only (a Python unit "
                          "has no model-exchange interface)")
    descs, tables = unit_tables(scene)
    check_scene(scene, tables)
    units: list[MEUnit] = []
    try:
        for spec in scene.units:
            md, table = descs[spec.name]
            units.append(MEUnit(spec.name, spec.fmu, md, table))  # type: ignore[arg-type]
        return _integrate(scene, units, progress)
    finally:
        for u in units:
            u.close()


def _integrate(scene: Scene, units: list[MEUnit],
               progress: Callable[[float], None] | None) -> Result:
    cv = _CVode()
    plan = make_plan(scene, units)
    wiring = [_Wiring(units[i], plan.input_vrs[i], plan.signals[i], plan.wires[i], units)
              for i in range(len(units))]
    system = _System(units, [wiring[i] for i in plan.resolve_order], plan, cv.data)
    lib = _mono_library()
    csys = None
    if lib is not None and _CSystem.usable(plan):
        csys = _CSystem(lib, units, plan, ctypes.cast(cv.data, c_void_p).value or 0)
    try:
        return _run(scene, units, plan, system, csys, cv, progress)
    finally:
        if csys is not None:
            csys.close()


def _run(scene: Scene, units: list[MEUnit], plan: Any, system: _System, csys: Any, cv: _CVode,
         progress: Callable[[float], None] | None) -> Result:
    rtol = scene.rtol or DEFAULT_RTOL
    specs = {s.name: s for s in scene.units}
    t0, t_end = scene.start_time, scene.stop_time

    # initialisation: parameters, inputs at t0, then event mode -> continuous-time mode
    for u in units:
        u.setup(t0, t_end, rtol, specs[u.name].parameters)
    for w in system.order:
        w.unit.check(w.apply(t0), "setting the inputs at the start")
    for u in units:
        u.check(int(u.fmu.exit_initialization()), "fmi2ExitInitializationMode")
    _event_iteration(units)

    with CVodeSolver(cv, system.nx) as solver:
        return _solve(scene, units, plan, system, csys, cv, progress, solver)


def _solve(scene: Scene, units: list[MEUnit], plan: Any, system: _System, csys: Any,
           cv: _CVode, progress: Callable[[float], None] | None, solver: CVodeSolver) -> Result:
    c = cv.cv
    rtol = scene.rtol or DEFAULT_RTOL
    atol = scene.atol or DEFAULT_ATOL
    t0, t_end = scene.start_time, scene.stop_time
    nx = system.nx
    y, yout, abstol = solver.y, solver.yout, solver.abstol
    ya, youta, aa = cv.data(y), cv.data(yout), cv.data(abstol)

    def read_states(addr: int) -> None:
        for u, off in zip(units, system.offsets):
            u.check(u._get_x(u.comp, addr + off, u.nx), "fmi2GetContinuousStates")
    read_states(ya)
    for u, off in zip(units, system.offsets):
        u.check(u._get_nom(u.comp, aa + off, u.nx), "fmi2GetNominalsOfContinuousStates")
    np.ctypeslib.as_array(ctypes.cast(aa, POINTER(c_double)), (nx,))[:] *= atol

    if csys is not None:         # CVODE calls the C system, Python only at outputs and events
        f_rhs, f_root = cv.rhs_type(csys.rhs), cv.root_type(csys.roots)
        system.load = csys.load  # type: ignore[method-assign]
    else:
        f_rhs, f_root = cv.rhs_type(system.rhs), cv.root_type(system.roots)  # kept alive
    mem = solver.create_bdf()
    chk = _checker(system.failure)
    chk(cv.init(mem, f_rhs, t0, y), "CVodeInit")
    if csys is not None:
        chk(cv.set_user_data(mem, csys.ptr), "CVodeSetUserData")
    chk(c.CVodeSVtolerances(mem, rtol, abstol), "CVodeSVtolerances")
    chk(solver.attach_dense_solver(), "CVodeSetLinearSolver")
    chk(c.CVodeSetMaxNumSteps(mem, MAX_STEPS), "CVodeSetMaxNumSteps")
    if system.nz:
        chk(cv.root_init(mem, system.nz, f_root), "CVodeRootInit")
        chk(c.CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn")

    # time events (the signals' jumps and kinks) and the end are CVODE's stop times
    stops = sorted({b for s in scene.inputs.values() for b in breakpoints(s, t0, t_end)})
    stops.append(t_end)
    n = int(round((t_end - t0) / scene.step))
    grid = [t0 + k * scene.step for k in range(0, n, scene.record_every)] + [t_end]
    events = 0

    event_log: list[tuple[float, list[float]]] = []
    totals = [0, 0]             # CVODE's steps and right-hand sides (its counters restart)

    def count() -> None:
        steps, nrhs, nlin = c_long(), c_long(), c_long()
        cv.num_steps(mem, byref(steps))
        cv.num_rhs(mem, byref(nrhs))
        cv.num_lin_rhs(mem, byref(nlin))            # of the difference-quotient Jacobians
        totals[0] += steps.value
        totals[1] += nrhs.value + nlin.value

    def restart(t: float) -> None:
        nonlocal events
        count()
        events += 1
        if events > MAX_EVENTS:
            raise MasterError(f"{scene.path}: more than {MAX_EVENTS} events by t = {t} (a "
                              "chattering switch?)")
        event_log.append((t, system.values(t, ya)))
        if _event_iteration(units, enter=True):
            read_states(ya)
        chk(c.CVodeReInit(mem, t, y), "CVodeReInit")

    wall0, cpu0 = _time.perf_counter(), _time.thread_time()
    system.record(t0, ya)
    next_out, next_stop = 1, 0
    chk(cv.set_stop_time(mem, stops[0]), "CVodeSetStopTime")
    tret = c_double(t0)
    tick = max(1, len(grid) // 20)
    while next_out < len(grid):
        # one internal step (roots are looked for over the step only, not at every output)
        flag = c.CVode(mem, t_end, y, byref(tret), CV_ONE_STEP)
        if flag < 0:
            why = system.failure[-1] if system.failure else ""
            raise MasterError(f"{scene.path}: CVODE failed (flag {flag}) at t = "
                              f"{tret.value} {why}")
        t = tret.value
        while next_out < len(grid) and grid[next_out] <= t:
            tout = grid[next_out]
            if tout == t:
                system.record(tout, ya)
            else:
                chk(cv.get_dky(mem, tout, 0, yout), "CVodeGetDky")
                system.record(tout, youta)
            if progress is not None and next_out % tick == 0:
                progress(next_out / (len(grid) - 1))
            next_out += 1
        if next_stop < len(stops) and t >= stops[next_stop]:
            next_stop += 1                           # a time event
            if next_stop < len(stops):
                restart(t)
                chk(cv.set_stop_time(mem, stops[next_stop]), "CVodeSetStopTime")
        elif flag == c.CV_ROOT_RETURN:
            restart(t)                               # a state event
    wall, cpu = _time.perf_counter() - wall0, _time.thread_time() - cpu0
    count()
    values = np.array(system.rec_v, dtype=float)
    if not np.all(np.isfinite(values)):
        raise MasterError(f"{scene.path}: a recorded variable is not finite")
    return Result(scene.name, np.array(system.rec_t), plan.record_names, plan.record_units,
                  values, wall, totals[0], 0, events=events, rhs_evals=totals[1], cpu_time=cpu,
                  event_times=np.array([e[0] for e in event_log]),
                  event_values=np.array([e[1] for e in event_log]).reshape(-1, system.rec_n))


def _checker(failure: list[str]) -> Callable[[int, str], None]:
    def chk(flag: int, what: str) -> None:
        if flag < 0:
            raise MasterError(f"{what} failed ({flag}) {failure[-1] if failure else ''}")
    return chk


def _event_iteration(units: list[MEUnit], enter: bool = False) -> bool:
    """(fmi2EnterEventMode if ``enter``), fmi2NewDiscreteStates until no unit needs more,
    fmi2EnterContinuousTimeMode; whether a unit changed its continuous states."""
    from fmpy.fmi2 import fmi2EventInfo

    changed = False
    for u in units:
        if enter:
            u.check(u._enter_event(u.comp), "fmi2EnterEventMode")
        info = fmi2EventInfo()
        for _ in range(100):
            u.check(u._new_discrete(u.comp, byref(info)), "fmi2NewDiscreteStates")
            if not info.newDiscreteStatesNeeded:
                break
        else:
            raise MasterError(f"{u.name}: the event iteration does not converge")
        if info.terminateSimulation:
            raise MasterError(f"{u.name}: the FMU asked to terminate the simulation")
        changed = changed or bool(info.valuesOfContinuousStatesChanged)
        u.check(u._enter_ct(u.comp), "fmi2EnterContinuousTimeMode")
    return changed
