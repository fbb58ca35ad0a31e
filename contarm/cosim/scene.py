"""Scene files (TOML) -> a typed, validated ``Scene``.

A scene names the simulation units (an FMU file, or the Python twin of the PID FMU), their
parameters, the input signals, the connections, the communication step, the stop time, the
recorded variables, the plots and the metrics. Layout (see ``scenarios/*.toml``)::

    name = "fig7"              # optional; default: the file's stem
    title = "..."
    stop_time = 1.0            # [s]
    step = 1e-5                # [s] communication step
    algorithm = "gauss-seidel" # or "jacobi", or "delayed-jacobi" (fmpy's SSP schedule), or
                               # "monolithic" (model exchange, one CVODE: cosim/monolithic.py;
                               # then rtol = ..., atol = ... its tolerances)
    extrapolate_inputs = false # first-order input extrapolation where a slave can interpolate
    rollback = true            # on fmi2Discard: restore the states and halve the step
    record_every = 1           # record every n-th communication point

    [units.arm]                # one table per unit, in stepping order
    fmu = "../build/ContinuumArm.fmu"   # relative to this file; or python = "JointPID"
    [units.arm.parameters]
    in_water = true

    [inputs]                   # input signals: "unit.variable" = {type = ..., ...}
    "arm.tau_e[1]" = { type = "step", t0 = 0.2, before = 0.0, after = 25.0 }

    [connections]              # "unit.input" = "unit.output"
    "pid.y[1]" = "arm.l[1]"

    [record]
    variables = ["arm.l[1]", "arm.phi"]

    [[plots]]                  # one panel each, stacked as in the paper's figure
    title = "..."; ylabel = "..."; variables = [...]; references = ["pid.r[1]"]
    x = "arm.p_tip[1]"         # optional: plot against this variable, not time (a path)
    xlabel = "x [m]"

    [metrics]
    step_time = 0.2
    end_time = 2.0             # optional: the response ends here (a later step follows)
    variables = ["arm.l[1]", "arm.phi"]
    [metrics.paper."arm.l[1]"] # the numbers the paper's text states, for the summary
    overshoot = 25.66
    [metrics.paper_plot."arm.l[1]"]  # the same read off its plot, where they disagree
    overshoot = 26

Every error is a ``SceneError`` that names the file, the key and what was expected.
Checks against the FMUs' model descriptions (names, causality) are done by the master.
"""
from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from . import signals as sig
from ..control.pid import PIDParams

ALGORITHMS = ("gauss-seidel", "jacobi", "delayed-jacobi", "monolithic")
PYTHON_UNITS = ("JointPID",)
METRIC_NAMES = ("overshoot", "rise_time", "settling_time", "final", "initial", "peak")
# A run records (stop_time - start_time) / (step * record_every) + 1 rows: at most MAX_ROWS
# (10^7 rows of ten variables are 800 MB of doubles), and takes at most MAX_STEPS
# communication steps (about three hours at 10 us per step). A scene beyond either is refused
# when it is loaded, before any memory is taken or any step made.
MAX_ROWS = 10_000_000
MAX_STEPS = 1_000_000_000


class SceneError(ValueError):
    """A scene file is invalid; the message names the file, the key and what was expected."""


@dataclass(frozen=True)
class UnitSpec:
    name: str
    fmu: Path | None                  # an FMU file, or
    python: str | None                # the name of a Python unit ("JointPID")
    parameters: dict[str, float | int | bool]


@dataclass(frozen=True)
class PlotSpec:
    title: str
    ylabel: str
    variables: tuple[str, ...]
    references: tuple[str, ...] = ()
    labels: tuple[str, ...] = ()
    x: str | None = None               # the horizontal axis: a recorded variable, else time
    xlabel: str = ""


@dataclass(frozen=True)
class MetricsSpec:
    step_time: float
    variables: tuple[str, ...]
    paper: dict[str, dict[str, float]] = field(default_factory=dict)
    notes: dict[str, dict[str, str]] = field(default_factory=dict)   # one sentence per row
    # the same metrics read off the paper's plots (where its text and plots disagree)
    paper_plot: dict[str, dict[str, float]] = field(default_factory=dict)
    end_time: float | None = None      # the step's response ends here (a later step follows)


@dataclass(frozen=True)
class Scene:
    path: Path
    name: str
    title: str
    stop_time: float
    step: float
    algorithm: str
    extrapolate_inputs: bool
    rollback: bool
    record_every: int
    units: tuple[UnitSpec, ...]
    inputs: dict[str, sig.Signal]
    connections: dict[str, str]          # destination input -> source output
    record: tuple[str, ...]
    plots: tuple[PlotSpec, ...]
    metrics: MetricsSpec | None
    start_time: float = 0.0
    rtol: float = 0.0                    # monolithic: CVODE's tolerances (0: the defaults)
    atol: float = 0.0
    # fmi2SetupExperiment tells the FMUs the stop time (not a scene-file key: off only to
    # repeat what the SSP tools do, which tell none)
    tell_stop_time: bool = True

    def unit(self, name: str) -> UnitSpec:
        for u in self.units:
            if u.name == name:
                return u
        raise KeyError(name)


class _Ctx:
    """Error reporting with the file name and a dotted key path."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def fail(self, key: str, expected: str, got: Any = dataclasses.MISSING) -> SceneError:
        what = "" if got is dataclasses.MISSING else f", got {got!r} ({type(got).__name__})"
        return SceneError(f"{self.path}: key '{key}': expected {expected}{what}")

    def table(self, d: Any, key: str) -> dict[str, Any]:
        if not isinstance(d, dict):
            raise self.fail(key, "a table", d)
        return d

    def keys(self, d: dict[str, Any], key: str, allowed: tuple[str, ...],
             required: tuple[str, ...] = ()) -> None:
        for k in d:
            if k not in allowed:
                where = f"{key}.{k}" if key else k
                raise self.fail(where, "one of the keys " + ", ".join(allowed) +
                                " (unknown key)")
        for k in required:
            if k not in d:
                where = f"{key}.{k}" if key else k
                raise self.fail(where, "this key to be present (missing)")

    def number(self, d: dict[str, Any], key: str, path: str, default: float | None = None,
               positive: bool = False) -> float:
        if key not in d:
            if default is None:
                raise self.fail(path, "a number (missing)")
            return default
        v = d[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.fail(path, "a finite number", v)
        if positive and v <= 0:
            raise self.fail(path, "a positive number", v)
        return float(v)

    def boolean(self, d: dict[str, Any], key: str, path: str, default: bool) -> bool:
        v = d.get(key, default)
        if not isinstance(v, bool):
            raise self.fail(path, "true or false", v)
        return v

    def string(self, d: dict[str, Any], key: str, path: str, default: str | None = None) -> str:
        if key not in d:
            if default is None:
                raise self.fail(path, "a string (missing)")
            return default
        v = d[key]
        if not isinstance(v, str):
            raise self.fail(path, "a string", v)
        return v

    def _list(self, d: dict[str, Any], key: str, path: str, default: tuple[Any, ...] | None,
              what: str, ok: Callable[[Any], bool]) -> tuple[Any, ...]:
        """d[key] as a tuple when it is a list whose items all pass ``ok``."""
        if key not in d:
            if default is None:
                raise self.fail(path, f"a list of {what} (missing)")
            return default
        v = d[key]
        if not isinstance(v, list) or not all(ok(x) for x in v):
            raise self.fail(path, f"a list of {what}", v)
        return tuple(v)

    def strings(self, d: dict[str, Any], key: str, path: str,
                default: tuple[str, ...] | None = None) -> tuple[str, ...]:
        return self._list(d, key, path, default, "strings", lambda x: isinstance(x, str))

    def numbers(self, d: dict[str, Any], key: str, path: str,
                default: tuple[float, ...] | None = None) -> tuple[float, ...]:
        v = self._list(d, key, path, default, "numbers",
                       lambda x: isinstance(x, (int, float)) and not isinstance(x, bool))
        return tuple(float(x) for x in v)

    def varname(self, s: Any, path: str) -> str:
        if not isinstance(s, str) or "." not in s or s.startswith(".") or s.endswith("."):
            raise self.fail(path, "a variable name 'unit.variable'", s)
        return s


_SIGNAL_KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    # type: (allowed keys besides 'type', required keys)
    "constant": (("value",), ("value",)),
    "step": (("t0", "before", "after"), ("t0", "after")),
    "ramp": (("slope", "t0", "t1", "offset", "after"), ("slope",)),
    "table": (("times", "values"), ("times", "values")),
    "sines": (("amplitudes", "frequencies", "phases", "offset"), ("amplitudes", "frequencies")),
}


def _signal(ctx: _Ctx, d: Any, path: str) -> sig.Signal:
    if isinstance(d, (int, float)) and not isinstance(d, bool):
        return sig.Constant(float(d))
    d = ctx.table(d, path)
    kind = ctx.string(d, "type", f"{path}.type")
    if kind not in _SIGNAL_KEYS:
        raise ctx.fail(f"{path}.type", "one of " + ", ".join(_SIGNAL_KEYS), kind)
    allowed, required = _SIGNAL_KEYS[kind]
    ctx.keys(d, path, ("type",) + allowed, required)
    p = lambda k: f"{path}.{k}"  # noqa: E731
    try:
        if kind == "constant":
            return sig.Constant(ctx.number(d, "value", p("value")))
        if kind == "step":
            return sig.Step(t0=ctx.number(d, "t0", p("t0")),
                            before=ctx.number(d, "before", p("before"), 0.0),
                            after=ctx.number(d, "after", p("after")))
        if kind == "ramp":
            after = ctx.number(d, "after", p("after")) if "after" in d else None
            t1 = ctx.number(d, "t1", p("t1")) if "t1" in d else math.inf
            return sig.Ramp(slope=ctx.number(d, "slope", p("slope")),
                            t0=ctx.number(d, "t0", p("t0"), 0.0), t1=t1,
                            offset=ctx.number(d, "offset", p("offset"), 0.0), after=after)
        if kind == "table":
            return sig.Table(times=ctx.numbers(d, "times", p("times")),
                             values=ctx.numbers(d, "values", p("values")))
        return sig.Sines(amplitudes=ctx.numbers(d, "amplitudes", p("amplitudes")),
                         frequencies=ctx.numbers(d, "frequencies", p("frequencies")),
                         phases=ctx.numbers(d, "phases", p("phases"), ()),
                         offset=ctx.number(d, "offset", p("offset"), 0.0))
    except ValueError as exc:
        if isinstance(exc, SceneError):
            raise
        raise ctx.fail(path, f"a valid {kind} signal ({exc})") from None


def _unit(ctx: _Ctx, name: str, d: Any, base: Path) -> UnitSpec:
    path = f"units.{name}"
    d = ctx.table(d, path)
    ctx.keys(d, path, ("fmu", "python", "parameters"))
    if ("fmu" in d) == ("python" in d):
        raise ctx.fail(path, "exactly one of the keys 'fmu' (an FMU file) or 'python'")
    params_raw = ctx.table(d.get("parameters", {}), f"{path}.parameters")
    params: dict[str, float | int | bool] = {}
    for k, v in params_raw.items():
        if not isinstance(v, (bool, int, float)) or (isinstance(v, float) and not math.isfinite(v)):
            raise ctx.fail(f"{path}.parameters.{k}", "a finite number or a boolean", v)
        params[k] = v
    fmu: Path | None = None
    python: str | None = None
    if "fmu" in d:
        fmu = (base / ctx.string(d, "fmu", f"{path}.fmu")).resolve()
        if not fmu.is_file():
            raise ctx.fail(f"{path}.fmu", "an existing FMU file (build it with "
                           "'bash scripts/build.sh')", str(fmu))
    else:
        python = ctx.string(d, "python", f"{path}.python")
        if python not in PYTHON_UNITS:
            raise ctx.fail(f"{path}.python", "one of " + ", ".join(PYTHON_UNITS), python)
        known = {f.name: f.type for f in dataclasses.fields(PIDParams)}
        for k, v in params.items():
            if k not in known:
                raise ctx.fail(f"{path}.parameters.{k}",
                               "a JointPID parameter: " + ", ".join(known))
            if k == "derivative_on_measurement" and not isinstance(v, bool):
                raise ctx.fail(f"{path}.parameters.{k}", "true or false", v)
            if k != "derivative_on_measurement" and isinstance(v, bool):
                raise ctx.fail(f"{path}.parameters.{k}", "a number", v)
    return UnitSpec(name=name, fmu=fmu, python=python, parameters=params)


TOP_KEYS = ("name", "title", "stop_time", "step", "start_time", "algorithm",
            "extrapolate_inputs", "rollback", "record_every", "units", "inputs",
            "connections", "record", "plots", "metrics", "rtol", "atol")


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene file."""
    path = Path(path)
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except FileNotFoundError:
        raise SceneError(f"{path}: no such scene file") from None
    except IsADirectoryError:
        raise SceneError(f"{path}: a directory, not a scene file") from None
    except UnicodeDecodeError as exc:
        raise SceneError(f"{path}: not a text file in UTF-8 (byte {exc.start}: "
                         f"{exc.reason})") from None
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"{path}: not valid TOML: {exc}") from None
    except OSError as exc:
        raise SceneError(f"{path}: cannot read it ({exc.strerror or exc})") from None
    return parse_scene(doc, path)


def check_times(path: Path, start: float, stop: float, step: float, every: int,
                key: str = "stop_time") -> None:
    """The run's times: finite, ``stop > start``, ``step > 0``, and a run that fits
    (MAX_ROWS rows, MAX_STEPS steps); SceneError naming ``key`` otherwise."""
    ctx = _Ctx(path)
    for name, v in (("start_time", start), (key, stop), ("step", step)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ctx.fail(name, "a finite number", v)
    if not step > 0:
        raise ctx.fail("step", "a positive number", step)
    if not stop > start:
        raise ctx.fail(key, f"a number > start_time = {start}", stop)
    steps = (stop - start) / step
    if not steps <= MAX_STEPS:
        raise ctx.fail(key, f"a run of at most {MAX_STEPS:.0e} communication steps of "
                       f"{step:g} s (this one has {steps:.3g})", stop)
    rows = steps / every + 1
    if not rows <= MAX_ROWS:
        raise ctx.fail(key, f"a run of at most {MAX_ROWS:.0e} recorded rows (this one has "
                       f"{rows:.3g}: {steps:.3g} steps of {step:g} s, record_every = "
                       f"{every}); record fewer (record_every) or shorten it", stop)


def _per_metric(ctx: _Ctx, md: dict[str, Any], key: str,
                read: Callable[[dict[str, Any], str, str], Any]) -> dict[str, dict[str, Any]]:
    """metrics.<key>."<variable>".<metric> = value (paper numbers, notes), each value read by
    ``read(table, metric, path)``."""
    out: dict[str, dict[str, Any]] = {}
    for v, t in ctx.table(md.get(key, {}), f"metrics.{key}").items():
        where = f'metrics.{key}."{v}"'
        t = ctx.table(t, where)
        ctx.keys(t, where, METRIC_NAMES)
        out[v] = {k: read(t, k, f"{where}.{k}") for k in t}
    return out


def parse_scene(doc: dict[str, Any], path: Path) -> Scene:
    ctx = _Ctx(path)
    ctx.keys(doc, "", TOP_KEYS, ("stop_time", "step", "units"))
    base = path.parent
    start = ctx.number(doc, "start_time", "start_time", 0.0)
    stop = ctx.number(doc, "stop_time", "stop_time", positive=True)
    if stop <= start:
        raise ctx.fail("stop_time", f"a number > start_time = {start}", stop)
    step = ctx.number(doc, "step", "step", positive=True)
    algorithm = ctx.string(doc, "algorithm", "algorithm", "gauss-seidel")
    if algorithm not in ALGORITHMS:
        raise ctx.fail("algorithm", "one of " + ", ".join(ALGORITHMS), algorithm)
    every = doc.get("record_every", 1)
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise ctx.fail("record_every", "an integer >= 1", every)
    check_times(path, start, stop, step, every)
    tols = {k: ctx.number(doc, k, k, 0.0) for k in ("rtol", "atol")}
    for tol_key, tol in tols.items():
        if tol_key in doc and algorithm != "monolithic":
            raise ctx.fail(tol_key, "no solver tolerance: only the monolithic master has one",
                           tol)
        if tol_key in doc and not (0.0 < tol < 1.0):
            raise ctx.fail(tol_key, "a number in (0, 1)", tol)

    units_raw = ctx.table(doc["units"], "units")
    if not units_raw:
        raise ctx.fail("units", "at least one unit")
    units = tuple(_unit(ctx, n, d, base) for n, d in units_raw.items())
    names = {u.name for u in units}

    def check_unit(var: str, key: str) -> str:
        ctx.varname(var, key)
        unit = var.split(".", 1)[0]
        if unit not in names:
            raise ctx.fail(key, "a variable of one of the units " + ", ".join(sorted(names)),
                           var)
        return var

    inputs_raw = ctx.table(doc.get("inputs", {}), "inputs")
    inputs = {check_unit(k, f"inputs.{k}"): _signal(ctx, v, f'inputs."{k}"')
              for k, v in inputs_raw.items()}
    conns_raw = ctx.table(doc.get("connections", {}), "connections")
    connections: dict[str, str] = {}
    for dst, src in conns_raw.items():
        key = f'connections."{dst}"'
        check_unit(dst, key)
        if not isinstance(src, str):
            raise ctx.fail(key, "a source variable 'unit.output'", src)
        check_unit(src, key)
        if dst in inputs:
            raise ctx.fail(key, "an input driven by one source only (it is also in [inputs])")
        connections[dst] = src

    rec_raw = ctx.table(doc.get("record", {}), "record")
    ctx.keys(rec_raw, "record", ("variables",), ("variables",))
    record = tuple(check_unit(v, "record.variables")
                   for v in ctx.strings(rec_raw, "variables", "record.variables"))

    plots_raw = doc.get("plots", [])
    if not isinstance(plots_raw, list):
        raise ctx.fail("plots", "an array of tables [[plots]]", plots_raw)
    plots = []
    for j, pd in enumerate(plots_raw):
        key = f"plots[{j}]"
        pd = ctx.table(pd, key)
        ctx.keys(pd, key, ("title", "ylabel", "variables", "references", "labels", "x",
                           "xlabel"), ("ylabel", "variables"))
        vars_ = ctx.strings(pd, "variables", f"{key}.variables")
        refs = ctx.strings(pd, "references", f"{key}.references", ())
        x = ctx.string(pd, "x", f"{key}.x", "") or None
        for v in vars_ + refs + ((x,) if x else ()):
            if v not in record:
                raise ctx.fail(f"{key}.variables", "variables listed in record.variables", v)
        labels = ctx.strings(pd, "labels", f"{key}.labels", ())
        if labels and len(labels) != len(vars_):
            raise ctx.fail(f"{key}.labels", f"{len(vars_)} labels, one per variable", labels)
        plots.append(PlotSpec(title=ctx.string(pd, "title", f"{key}.title", ""),
                              ylabel=ctx.string(pd, "ylabel", f"{key}.ylabel"),
                              variables=vars_, references=refs, labels=labels, x=x,
                              xlabel=ctx.string(pd, "xlabel", f"{key}.xlabel", "")))

    metrics: MetricsSpec | None = None
    if "metrics" in doc:
        md = ctx.table(doc["metrics"], "metrics")
        ctx.keys(md, "metrics", ("step_time", "end_time", "variables", "paper", "paper_plot",
                                 "notes"),
                 ("step_time", "variables"))
        mvars = ctx.strings(md, "variables", "metrics.variables")
        for v in mvars:
            if v not in record:
                raise ctx.fail("metrics.variables", "variables listed in record.variables", v)
        paper: dict[str, dict[str, float]] = _per_metric(ctx, md, "paper", ctx.number)
        notes: dict[str, dict[str, str]] = _per_metric(ctx, md, "notes", ctx.string)
        plot: dict[str, dict[str, float]] = _per_metric(ctx, md, "paper_plot", ctx.number)
        step_time = ctx.number(md, "step_time", "metrics.step_time")
        end_time = ctx.number(md, "end_time", "metrics.end_time", math.inf)
        if not end_time > step_time:
            raise ctx.fail("metrics.end_time", f"a time after step_time = {step_time:g}",
                           end_time)
        metrics = MetricsSpec(step_time=step_time, variables=mvars, paper=paper, notes=notes,
                              paper_plot=plot,
                              end_time=None if math.isinf(end_time) else end_time)

    return Scene(path=path, name=ctx.string(doc, "name", "name", path.stem),
                 title=ctx.string(doc, "title", "title", ""), stop_time=stop, step=step,
                 algorithm=algorithm,
                 extrapolate_inputs=ctx.boolean(doc, "extrapolate_inputs",
                                                "extrapolate_inputs", False),
                 rollback=ctx.boolean(doc, "rollback", "rollback", True),
                 record_every=every, units=units, inputs=inputs, connections=connections,
                 record=record, plots=tuple(plots), metrics=metrics, start_time=start,
                 rtol=tols["rtol"], atol=tols["atol"])


def with_python_pid(scene: Scene) -> Scene:
    """The same scene with every JointPID FMU replaced by the Python controller (same law).
    A monolithic scene stays as it is: its continuous law is the FMU's model exchange."""
    if scene.algorithm == "monolithic":
        return scene
    units = tuple(
        UnitSpec(u.name, None, "JointPID", u.parameters)
        if u.fmu is not None and u.fmu.stem == "JointPID" else u for u in scene.units)
    return dataclasses.replace(scene, units=units)


def with_parameters(scene: Scene, changes: dict[str, float | int | bool]) -> Scene:
    """The same scene with unit parameters changed: ``{"arm.C_n": 0.6}``."""
    units = []
    for u in scene.units:
        mine = {k.split(".", 1)[1]: v for k, v in changes.items() if k.split(".", 1)[0] == u.name}
        units.append(dataclasses.replace(u, parameters={**u.parameters, **mine}))
    unknown = {k.split(".", 1)[0] for k in changes} - {u.name for u in scene.units}
    if unknown:
        raise SceneError(f"{scene.path}: --set names unknown units: {', '.join(sorted(unknown))}")
    return dataclasses.replace(scene, units=tuple(units))


def with_step(scene: Scene, step: float, record_step: float | None = None) -> Scene:
    """The same scene at another communication step (recorded every ``record_step``)."""
    every = 1 if record_step is None else max(1, int(round(record_step / step)))
    check_times(scene.path, scene.start_time, scene.stop_time, step, every)
    return dataclasses.replace(scene, step=step, record_every=every)


def with_stop(scene: Scene, stop: float | None, key: str = "--stop") -> Scene:
    """The same scene ending at ``stop`` (None: as it is), checked as the loader checks
    ``stop_time``."""
    if stop is None:
        return scene
    check_times(scene.path, scene.start_time, stop, scene.step, scene.record_every, key)
    return dataclasses.replace(scene, stop_time=float(stop))


def parameter_problem(value: float | int | bool, type_: str) -> str | None:
    """Why ``value`` cannot be a parameter of the FMI type ``type_`` (None if it can): an
    Integer takes only integral numbers (``n_quad = 12.9`` is not silently 12), a Real no
    boolean."""
    if type_ == "Integer":
        if isinstance(value, bool) or float(value) != math.floor(value) or \
                not -2**31 <= value < 2**31:
            return "an integral number (an Integer parameter)"
    elif type_ == "Real" and isinstance(value, bool):
        return "a number (a Real parameter)"
    return None
