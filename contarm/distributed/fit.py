"""Least-squares calibration of scene parameters (``scipy.optimize.least_squares``) to

- target metrics: ``fig5_water:arm.l[1].overshoot=6.9%`` (a step metric of a variable of a
  scene; ``±0.2`` or ``+-0.2`` after the value sets its uncertainty, else 5 % of it), or
- a measured time series: a CSV of ``time`` and some recorded variables (``l[1]``,
  ``arm.l[1]``, ``l1`` and ``arm.l[1] [m]`` all name the arm's ``l[1]``; ``phi``), the model
  interpolated onto the measured times.

Each residual is (model - target) / sigma; a series column's sigma is, unless given, its
measured range, so that columns of different units weigh alike. Runs happen on an
``Executor``: the finite-difference columns of the Jacobian (forward steps of ``diff_step``
relative to the parameter, backwards at an upper bound) are all submitted at once, so a
cluster evaluates them in parallel.

Bounds, per parameter: the ``min``/``max`` of the FMU's modelDescription.xml where it gives
them; else the range of the parameter's row in the C tables, as ``contarm.model.params``
(``ARM_PARAM_ROWS``, ``ARM_FMU_SETTING_ROWS``) and ``contarm.control.pid``
(``PID_PARAM_ROWS``) carry them: the ranges the FMUs validate (C_n, C_f, C_top, d >= 0, ...);
else none.

Confidence intervals come from the Jacobian J at the solution: cov = s^2 (J^T J)^-1 with
s^2 = 2 cost / (m - n) when there are more residuals m than parameters n (the residuals'
own scatter), else s^2 = 1 (the targets' sigmas taken as known). A parameter that lies on a
direction the residuals do not see (a singular value of J below ``RANK_TOL`` of the largest)
is *not identified*: its interval is infinite.
"""
from __future__ import annotations

import csv
import dataclasses
import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..control.pid import PID_PARAM_ROWS
from ..cosim.units import describe_fmu
from ..cosim.scene import Scene
from ..model import params as model_params
from ..param_rows import ParamRow
from .cluster import Executor, RunSpec
from .runner import METRIC_FIELDS, OK, Value

RANK_TOL = 1e-6
# modelIdentifier -> the rows of its parameter table
TABLES: dict[str, tuple[ParamRow, ...]] = {
    "ContinuumArm": model_params.ARM_PARAM_ROWS + model_params.ARM_FMU_SETTING_ROWS,
    "JointPID": PID_PARAM_ROWS,
}


class FitError(ValueError):
    """A target, a measured file or a parameter is invalid, or a run of the fit failed."""


def number(text: str, where: str) -> float:
    """float(text), or a FitError that quotes ``where``."""
    try:
        return float(text)
    except ValueError:
        raise FitError(f"{where}: {text!r} is not a number") from None


# ---- what is fitted to ---------------------------------------------------------------------

@dataclass(frozen=True)
class Target:
    scene: str           # the scene's name
    variable: str        # "arm.l[1]"
    metric: str          # one of runner.METRIC_FIELDS
    value: float
    sigma: float

    @property
    def label(self) -> str:
        return f"{self.scene}:{self.variable}.{self.metric}"


_SIGMA = re.compile(r"^(.*?)(?:±|\+-|\+/-)(.*)$")


def parse_target(text: str, default_scene: str) -> Target:
    """'[scene:]variable.metric=value[%][±sigma]' -> Target."""
    where = f"--target {text}"
    lhs, sep, rhs = text.partition("=")
    if not sep:
        raise FitError(f"{where}: expected [scene:]unit.variable.metric=value")
    scene, colon, rest = lhs.partition(":")
    if not colon or "." in scene:
        scene, rest = default_scene, lhs
    variable, dot, metric = rest.strip().rpartition(".")
    if not dot or "." not in variable or metric not in METRIC_FIELDS:
        raise FitError(f"{where}: expected unit.variable.metric with metric one of "
                       + ", ".join(METRIC_FIELDS))
    m = _SIGMA.match(rhs)
    value_text, sigma_text = (m.group(1), m.group(2)) if m else (rhs, "")
    try:
        value = float(value_text.strip().rstrip("%"))
        sigma = float(sigma_text.strip().rstrip("%")) if sigma_text.strip() else \
            0.05 * abs(value)
    except ValueError:
        raise FitError(f"{where}: {rhs!r} is not a number [± a number]") from None
    if not sigma > 0 or not math.isfinite(value):
        raise FitError(f"{where}: the uncertainty must be > 0 (give ±sigma for a target of 0)")
    return Target(scene.strip(), variable, metric, value, sigma)


@dataclass(frozen=True)
class Measured:
    scene: str
    time: np.ndarray
    columns: dict[str, np.ndarray]       # "arm.l[1]" -> values at ``time``
    sigma: dict[str, float]

    def labels(self) -> list[str]:
        return [f"{self.scene}:{c}(t)" for c in self.columns]


def column_name(header: str, unit: str = "arm") -> str:
    """'l[1]', 'arm.l[1]', 'l1', 'arm.l[1] [m]' -> 'arm.l[1]'; 'phi' -> 'arm.phi'."""
    name = re.sub(r"\s*\[[^\]]*\]\s*$", "", header.strip()) if " " in header.strip() \
        else header.strip()
    m = re.fullmatch(r"([A-Za-z_]+)(\d+)", name.split(".")[-1])
    if m:
        name = name[: len(name) - len(m.group(0))] + f"{m.group(1)}[{m.group(2)}]"
    return name if "." in name else f"{unit}.{name}"


def read_measured(path: Path, scene: str, sigma: dict[str, float] | None = None,
                  unit: str = "arm") -> Measured:
    """A CSV of time and measured variables (see the module's docstring)."""
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    except OSError as exc:
        raise FitError(f"--data {path}: {exc.strerror or exc}") from None
    if len(rows) < 3:
        raise FitError(f"--data {path}: expected a header and at least two rows")
    head = [column_name(h, unit) for h in rows[0]]
    if head[0].split(".", 1)[1] not in ("time", "t"):
        raise FitError(f"--data {path}: the first column must be the time, not {rows[0][0]!r}")
    try:
        data = np.array([[float(x) for x in r] for r in rows[1:]], dtype=float)
    except ValueError as exc:
        raise FitError(f"--data {path}: {exc}") from None
    if data.shape[1] != len(head) or not np.all(np.isfinite(data)):
        raise FitError(f"--data {path}: every row needs {len(head)} finite numbers")
    t = data[:, 0]
    if np.any(np.diff(t) <= 0):
        raise FitError(f"--data {path}: the times must increase")
    cols = {h: data[:, j] for j, h in enumerate(head) if j > 0}
    given = dict(sigma or {})
    sig = {}
    for c, y in cols.items():
        s = given.pop(c, None)
        span = float(y.max() - y.min())
        sig[c] = s if s is not None else (span if span > 0 else 1.0)
    if given:
        raise FitError(f"--sigma {', '.join(given)}: not a column of {path}")
    return Measured(scene, t, cols, sig)


# ---- the parameters ------------------------------------------------------------------------

def _md_bound(v: Any, attr: str) -> float | None:
    for src in (v, getattr(v, "declaredType", None)):
        raw = getattr(src, attr, None) if src is not None else None
        if raw is not None:
            return float(raw)
    return None


def parameter_bounds(scene: Scene, name: str) -> tuple[float, float, str]:
    """(lower, upper, where they come from) of a unit parameter 'unit.param'."""
    unit, _, param = name.partition(".")
    try:
        spec = scene.unit(unit)
    except KeyError:
        raise FitError(f"--param {name}: the scene has no unit '{unit}'") from None
    ident = "JointPID" if spec.fmu is None else ""
    if spec.fmu is not None:
        md, _ = describe_fmu(spec.fmu)
        ident = md.coSimulation.modelIdentifier
        var = next((v for v in md.modelVariables if v.name == param), None)
        if var is None or var.causality != "parameter":
            raise FitError(f"--param {name}: '{param}' is not a parameter of {spec.fmu.name}")
        lo, hi = _md_bound(var, "min"), _md_bound(var, "max")
        if lo is not None or hi is not None:
            return (-math.inf if lo is None else lo, math.inf if hi is None else hi,
                    "modelDescription.xml")
    for row in TABLES.get(ident, ()):
        if param in row.element_names():
            return (-math.inf if row.lo is None else row.lo,
                    math.inf if row.hi is None else row.hi, f"the {ident} parameter table")
    return -math.inf, math.inf, "none"


@dataclass
class Problem:
    """What is fitted: parameters (with start values and bounds), scenes, targets, series."""

    names: list[str]
    x0: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    bound_source: list[str]
    scenes: dict[str, Scene]
    targets: list[Target] = field(default_factory=list)
    measured: list[Measured] = field(default_factory=list)

    @classmethod
    def build(cls, names: list[str], scenes: dict[str, Scene], targets: list[Target],
              measured: list[Measured], start: dict[str, float] | None = None) -> "Problem":
        """Start values: ``start``, else the first scene's value of the parameter, else the
        FMU's start value."""
        if not names:
            raise FitError("--param: name at least one parameter to fit")
        if len(set(names)) != len(names):
            raise FitError("--param: a parameter is named twice")
        if not targets and not measured:
            raise FitError("give --target metrics or --data with a measured series")
        for t in targets:
            if t.scene not in scenes:
                raise FitError(f"--target {t.label}: no scene '{t.scene}' (scenes: "
                               f"{', '.join(scenes)})")
            mspec = scenes[t.scene].metrics
            if mspec is None or t.variable not in mspec.variables:
                raise FitError(f"--target {t.label}: {t.variable} is not among the metric "
                               f"variables of {t.scene}")
        for ms in measured:
            missing = [c for c in ms.columns if c not in scenes[ms.scene].record]
            if missing:
                raise FitError(f"--data: {', '.join(missing)} not recorded by {ms.scene}")
            sc = scenes[ms.scene]
            if ms.time[0] < sc.start_time - 1e-12 or ms.time[-1] > sc.stop_time + 1e-12:
                raise FitError(f"--data: times {ms.time[0]:g}..{ms.time[-1]:g} s outside "
                               f"the scene's {sc.start_time:g}..{sc.stop_time:g} s")
        first = next(iter(scenes.values()))
        x0, lo, hi, src = [], [], [], []
        for n in names:
            a, b, where = parameter_bounds(first, n)
            x0.append(float((start or {}).get(n, _start_value(first, n))))
            lo.append(a)
            hi.append(b)
            src.append(where)
        x = np.array(x0)
        low, up = np.array(lo), np.array(hi)
        if np.any(x < low) or np.any(x > up):
            raise FitError("a start value lies outside its bounds: " + ", ".join(
                f"{n} = {v:g} not in [{a:g}, {b:g}]" for n, v, a, b in zip(names, x, low, up)
                if not a <= v <= b))
        return cls(list(names), x, low, up, src, scenes, list(targets), list(measured))

    def labels(self) -> list[str]:
        return [t.label for t in self.targets] + [lab for m in self.measured
                                                  for lab in m.labels()]

    def overrides(self, x: np.ndarray) -> dict[str, Value]:
        return {n: float(v) for n, v in zip(self.names, x)}

    def residuals(self, rows: dict[str, dict[str, Any]]) -> np.ndarray:
        """The residual vector from one run per scene (rows by scene name)."""
        out: list[float] = []
        for t in self.targets:
            out.append((rows[t.scene][f"{t.variable}.{t.metric}"] - t.value) / t.sigma)
        for ms in self.measured:
            row = rows[ms.scene]
            for c, y in ms.columns.items():
                model = np.interp(ms.time, row["series.time"], row[f"series.{c}"])
                out.extend(((model - y) / ms.sigma[c]).tolist())
        return np.array(out, dtype=float)

    def needs_series(self, scene: str) -> bool:
        return any(m.scene == scene for m in self.measured)


def _start_value(scene: Scene, name: str) -> float:
    unit, _, param = name.partition(".")
    spec = scene.unit(unit)
    if param in spec.parameters:
        return float(spec.parameters[param])
    if spec.fmu is None:
        from ..control.pid import PIDParams
        return float(getattr(PIDParams(), param))
    md, _ = describe_fmu(spec.fmu)
    var = next(v for v in md.modelVariables if v.name == param)
    return float(var.start)


# ---- evaluation on the executor ------------------------------------------------------------

class Evaluator:
    """Residuals and finite-difference Jacobians of a Problem, the runs of one call all
    submitted at once; every point evaluated is kept (``history``)."""

    def __init__(self, problem: Problem, executor: Executor, diff_step: float = 1e-2,
                 log: Callable[[str], None] | None = None) -> None:
        self.p = problem
        self.ex = executor
        self.diff_step = diff_step
        self.log = log
        self.specs: dict[str, RunSpec] = {n: executor.spec(s, problem.needs_series(n))
                                          for n, s in problem.scenes.items()}
        self._cache: dict[bytes, np.ndarray] = {}
        self.history: list[tuple[np.ndarray, float]] = []   # (x, cost)
        self.runs = 0

    def evaluate(self, points: list[np.ndarray]) -> list[np.ndarray]:
        """Residual vectors at the points (cached ones not run again)."""
        todo = [x for x in points if x.tobytes() not in self._cache]
        uniq = list({x.tobytes(): x for x in todo}.values())
        jobs = [(self.specs[s], self.p.overrides(x)) for x in uniq for s in self.p.scenes]
        rows = self.ex.run(jobs) if jobs else []
        self.runs += len(jobs)
        k = 0
        for x in uniq:
            got: dict[str, dict[str, Any]] = {}
            for s in self.p.scenes:
                row = rows[k]
                k += 1
                if row["status"] != OK:
                    raise FitError(f"the run of {s} at " + ", ".join(
                        f"{n} = {v:.6g}" for n, v in zip(self.p.names, x)) +
                        f" failed ({row['status']}): {row['message']}")
                got[s] = row
            r = self.p.residuals(got)
            self._cache[x.tobytes()] = r
            cost = 0.5 * float(r @ r)
            self.history.append((x.copy(), cost))
            if self.log:
                self.log("  " + ", ".join(f"{n} = {v:.6g}" for n, v in zip(self.p.names, x))
                         + f": cost {cost:.6g}")
        return [self._cache[x.tobytes()] for x in points]

    def residuals(self, x: np.ndarray) -> np.ndarray:
        return self.evaluate([np.asarray(x, dtype=float)])[0]

    def steps(self, x: np.ndarray) -> np.ndarray:
        """The finite-difference step of each parameter (negative at an upper bound)."""
        h = self.diff_step * np.maximum(np.abs(x), np.maximum(np.abs(self.p.x0), 1e-3))
        return np.where(x + h > self.p.upper, -h, h)

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        h = self.steps(x)
        points = [x] + [x + h[j] * np.eye(len(x))[j] for j in range(len(x))]
        r0, *rs = self.evaluate(points)
        return np.column_stack([(r - r0) / h[j] for j, r in enumerate(rs)])


# ---- the fit -------------------------------------------------------------------------------

@dataclass
class FitResult:
    names: list[str]
    x0: np.ndarray
    x: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    bound_source: list[str]
    stderr: np.ndarray              # inf where not identified
    ci_low: np.ndarray              # 95 %
    ci_high: np.ndarray
    identified: list[bool]
    correlation: np.ndarray
    singular_values: np.ndarray
    labels: list[str]
    residuals0: np.ndarray
    residuals: np.ndarray
    cost0: float
    cost: float
    dof: int
    s2: float
    success: bool
    message: str
    runs: int
    wall_time: float
    history: list[tuple[np.ndarray, float]] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        def plain(v: Any) -> Any:
            if isinstance(v, np.ndarray):
                return [plain(x) for x in v.tolist()]
            if isinstance(v, list):
                return [plain(x) for x in v]
            if isinstance(v, tuple):
                return [plain(x) for x in v]
            if isinstance(v, float) and not math.isfinite(v):
                return str(v)
            return v
        d = {k: plain(v) for k, v in dataclasses.asdict(self).items() if k != "history"}
        d["history"] = [{"x": plain(x), "cost": c} for x, c in self.history]
        return d


def confidence(J: np.ndarray, cost: float) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                   list[bool], float, int, np.ndarray]:
    """(stderr, half width of the 95 % interval, correlation, identified, s^2, dof,
    singular values) from the Jacobian at the solution (see the module's docstring)."""
    from scipy.stats import norm, t as student

    m, n = J.shape
    _, sv, vt = np.linalg.svd(J, full_matrices=True)
    sv_full = np.zeros(n)
    sv_full[:len(sv)] = sv
    keep = sv_full > RANK_TOL * (sv_full[0] if sv_full[0] > 0 else 1.0)
    dof = m - n
    s2 = 2.0 * cost / dof if dof > 0 else 1.0
    v_keep = vt[keep].T
    cov = (v_keep / sv_full[keep] ** 2) @ v_keep.T * s2
    null = vt[~keep].T
    identified = [bool(np.all(np.abs(null[j]) < 1e-3)) if null.size else True
                  for j in range(n)]
    stderr = np.where(identified, np.sqrt(np.maximum(np.diag(cov), 0.0)), np.inf)
    q = float(student.ppf(0.975, dof)) if dof > 0 else float(norm.ppf(0.975))
    d = np.sqrt(np.maximum(np.diag(cov), 1e-300))
    corr = cov / np.outer(d, d)
    return stderr, q * stderr, corr, identified, s2, dof, sv_full


def fit(problem: Problem, executor: Executor, diff_step: float = 1e-2, tol: float = 1e-6,
        max_nfev: int = 60, log: Callable[[str], None] | None = None) -> FitResult:
    """Fit the problem's parameters; the Jacobian's columns run in parallel."""
    from scipy.optimize import least_squares

    t0 = time.perf_counter()
    ev = Evaluator(problem, executor, diff_step, log)
    r0 = ev.residuals(problem.x0)
    sol = least_squares(ev.residuals, problem.x0, jac=ev.jacobian,
                        bounds=(problem.lower, problem.upper), method="trf", x_scale="jac",
                        ftol=tol, xtol=tol, gtol=tol, max_nfev=max_nfev)
    x = np.asarray(sol.x, dtype=float)
    r = ev.residuals(x)
    J = ev.jacobian(x)
    cost = 0.5 * float(r @ r)
    stderr, half, corr, ident, s2, dof, sv = confidence(J, cost)
    return FitResult(list(problem.names), problem.x0.copy(), x, problem.lower.copy(),
                     problem.upper.copy(), list(problem.bound_source), stderr,
                     np.maximum(x - half, problem.lower), np.minimum(x + half, problem.upper),
                     ident, corr, sv, problem.labels(), r0, r, 0.5 * float(r0 @ r0), cost,
                     dof, s2, bool(sol.success), str(sol.message), ev.runs,
                     time.perf_counter() - t0, ev.history)


def synthetic(scene: Scene, truth: dict[str, Value], times: np.ndarray,
              noise: dict[str, float], seed: int = 0) -> Measured:
    """A 'measured' series made by the model itself: ``scene`` run with ``truth``, its
    variables ``noise`` (name -> standard deviation) sampled at ``times`` plus Gaussian noise
    of that size (``sigma`` = the noise, as a measurement would state it)."""
    from ..cosim.master import run_scene
    from ..cosim.scene import with_parameters

    res = run_scene(with_parameters(scene, truth))
    rng = np.random.default_rng(seed)
    cols = {v: np.interp(times, res.time, res.column(v)) + rng.normal(0.0, s, len(times))
            for v, s in noise.items()}
    return Measured(scene.name, np.asarray(times, dtype=float), cols, dict(noise))


def write_measured(ms: Measured, path: Path) -> Path:
    """The series as a CSV that ``read_measured`` (and ``fit --data``) reads."""
    path.parent.mkdir(parents=True, exist_ok=True)
    data = np.column_stack([ms.time] + list(ms.columns.values()))
    np.savetxt(path, data, delimiter=",", header=",".join(["time"] + list(ms.columns)),
               comments="", fmt="%.17g")
    return path
