"""The runs of a sweep: a grid, random or Latin-hypercube samples, or the rows of a CSV file.

Each run is a set of scene parameter overrides, ``{"arm.C_n": 0.6, "arm.C_top": 0.0}``, as
``python -m contarm run --set`` takes them. The grammar of the command line:

- a grid axis: ``arm.C_n=0.4:1.6:7`` (7 points from 0.4 to 1.6, both included),
  ``arm.C_top=0,0.6,1.17`` (a list) or ``arm.in_water=true`` (one value); the grid is every
  combination of its axes, the last axis varying fastest;
- a distribution: ``arm.k1=normal(700,35)``, ``uniform(lo,hi)``, ``lognormal(mu,sigma)`` (of
  the logarithm), ``triangular(lo,mode,hi)``; ``samples`` draws ``n`` rows by plain random
  sampling or by Latin-hypercube sampling (each parameter's range cut into ``n`` strata of
  equal probability, one sample in each), reproducibly from a seed;
- a CSV file: a header of parameter names, one row per run.

Every error is a ``DesignError`` that quotes the offending text.
"""
from __future__ import annotations

import csv
import itertools
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

Value = float | int | bool


class DesignError(ValueError):
    """A grid axis, a distribution or a CSV file of runs is invalid."""


@dataclass(frozen=True)
class Design:
    names: tuple[str, ...]                    # the varied parameters, "unit.parameter"
    rows: tuple[dict[str, Value], ...]        # one per run, in run order
    kind: str                                 # "grid", "random", "lhs" or "csv"
    axes: tuple[tuple[Value, ...], ...] = ()  # grid: the values of each axis

    def describe(self) -> str:
        """One line: what the runs are."""
        if self.kind == "grid":
            return f"grid of {len(self.rows)} runs: " + " x ".join(
                f"{n} ({len(a)} values)" for n, a in zip(self.names, self.axes))
        if self.kind == "csv":
            return f"{len(self.rows)} runs from a CSV file: " + ", ".join(self.names)
        return f"{len(self.rows)} {'Latin-hypercube' if self.kind == 'lhs' else 'random'} " \
               f"samples of " + ", ".join(self.names)


def parse_value(text: str, where: str) -> Value:
    """'0.6' -> 0.6, '3' -> 3, 'true' -> True (as ``--set`` reads a value)."""
    low = text.strip().lower()
    if low in ("true", "false"):
        return low == "true"
    try:
        return int(low) if low.lstrip("-").isdigit() else float(low)
    except ValueError:
        raise DesignError(f"{where}: {text!r} is not a number or a boolean") from None


def _name(key: str, where: str) -> str:
    key = key.strip()
    unit, dot, param = key.partition(".")
    if not dot or not unit or not param:
        raise DesignError(f"{where}: {key!r} is not a parameter name 'unit.parameter'")
    return key


def _unique(names: list[str], where: str) -> tuple[str, ...]:
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise DesignError(f"{where}: {', '.join(twice)} given more than once")
    return tuple(names)


def grid_axis(spec: str) -> tuple[str, tuple[Value, ...]]:
    """'arm.C_n=0.4:1.6:7' -> ('arm.C_n', (0.4, 0.6, ..., 1.6)); lists and single values too."""
    where = f"--grid {spec}"
    key, sep, values = spec.partition("=")
    if not sep:
        raise DesignError(f"{where}: expected unit.parameter=lo:hi:n or =v1,v2,...")
    name = _name(key, where)
    if ":" in values:
        parts = values.split(":")
        if len(parts) != 3:
            raise DesignError(f"{where}: a range is lo:hi:n")
        lo, hi = (float(parse_value(p, where)) for p in parts[:2])
        n = parse_value(parts[2], where)
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise DesignError(f"{where}: n = {parts[2]!r} must be an integer >= 1")
        if n == 1 and lo != hi:
            raise DesignError(f"{where}: one point cannot span {lo:g}..{hi:g}")
        # 12 significant digits: 0.4:1.6:4 gives 1.2, not linspace's 1.2000000000000002
        return name, tuple(float(f"{x:.12g}") for x in np.linspace(lo, hi, n))
    items = [v for v in values.split(",") if v.strip()]
    if not items:
        raise DesignError(f"{where}: no values")
    return name, tuple(parse_value(v, where) for v in items)


def grid(specs: list[str]) -> Design:
    """Every combination of the axes (the last one varies fastest)."""
    if not specs:
        raise DesignError("--grid: at least one axis")
    axes = [grid_axis(s) for s in specs]
    names = _unique([n for n, _ in axes], "--grid")
    rows = tuple(dict(zip(names, combo)) for combo in itertools.product(*(a for _, a in axes)))
    return Design(names, rows, "grid", tuple(a for _, a in axes))


# ---- distributions: name -> (number of arguments, check, inverse CDF)

def _ppf_normal(a: list[float], u: np.ndarray) -> np.ndarray:
    from scipy.stats import norm
    return np.asarray(norm.ppf(u, loc=a[0], scale=a[1]))


def _ppf_uniform(a: list[float], u: np.ndarray) -> np.ndarray:
    return a[0] + (a[1] - a[0]) * u


def _ppf_lognormal(a: list[float], u: np.ndarray) -> np.ndarray:
    return np.exp(_ppf_normal(a, u))


def _ppf_triangular(a: list[float], u: np.ndarray) -> np.ndarray:
    from scipy.stats import triang
    lo, mode, hi = a
    return np.asarray(triang.ppf(u, c=(mode - lo) / (hi - lo), loc=lo, scale=hi - lo))


DISTRIBUTIONS: dict[str, tuple[int, Callable[[list[float]], str | None],
                               Callable[[list[float], np.ndarray], np.ndarray]]] = {
    "normal": (2, lambda a: None if a[1] > 0 else "sigma must be > 0", _ppf_normal),
    "uniform": (2, lambda a: None if a[1] > a[0] else "hi must be > lo", _ppf_uniform),
    "lognormal": (2, lambda a: None if a[1] > 0 else "sigma must be > 0", _ppf_lognormal),
    "triangular": (3, lambda a: None if a[0] <= a[1] <= a[2] and a[0] < a[2]
                   else "lo <= mode <= hi, lo < hi", _ppf_triangular),
}
_DIST = re.compile(r"^\s*([a-z]+)\s*\(([^()]*)\)\s*$")


@dataclass(frozen=True)
class Distribution:
    name: str           # the parameter, "unit.parameter"
    kind: str           # a key of DISTRIBUTIONS
    args: tuple[float, ...]

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The values at probabilities u (the inverse CDF)."""
        return DISTRIBUTIONS[self.kind][2](list(self.args), u)


def distribution(spec: str) -> Distribution:
    """'arm.k1=normal(700,35)' -> Distribution('arm.k1', 'normal', (700.0, 35.0))."""
    where = f"--dist {spec}"
    key, sep, rest = spec.partition("=")
    m = _DIST.match(rest) if sep else None
    if m is None or m.group(1) not in DISTRIBUTIONS:
        raise DesignError(f"{where}: expected unit.parameter=KIND(a,b) with KIND one of "
                          + ", ".join(DISTRIBUTIONS))
    kind = m.group(1)
    nargs, check, _ = DISTRIBUTIONS[kind]
    args = [float(parse_value(a, where)) for a in m.group(2).split(",") if a.strip()]
    if len(args) != nargs or not all(math.isfinite(a) for a in args):
        raise DesignError(f"{where}: {kind} takes {nargs} finite numbers")
    problem = check(args)
    if problem:
        raise DesignError(f"{where}: {problem}")
    return Distribution(_name(key, where), kind, tuple(args))


def samples(n: int, specs: list[str], method: str = "lhs", seed: int = 0) -> Design:
    """``n`` rows drawn from the distributions, by ``method`` "lhs" or "random"."""
    if n < 1:
        raise DesignError(f"--samples {n}: must be >= 1")
    if not specs:
        raise DesignError("--samples: give each varied parameter a --dist")
    dists = [distribution(s) for s in specs]
    names = _unique([d.name for d in dists], "--dist")
    if method == "lhs":
        from scipy.stats import qmc
        u = qmc.LatinHypercube(d=len(dists), rng=np.random.default_rng(seed)).random(n)
    elif method == "random":
        u = np.random.default_rng(seed).random((n, len(dists)))
    else:
        raise DesignError(f"--method {method}: expected lhs or random")
    cols = [d.ppf(u[:, j]) for j, d in enumerate(dists)]
    rows = tuple({name: float(col[i]) for name, col in zip(names, cols)} for i in range(n))
    return Design(names, rows, method)


def from_csv(path: Path) -> Design:
    """The rows of a CSV file whose header names the parameters."""
    try:
        with open(path, newline="") as f:
            table = [r for r in csv.reader(f) if r and any(c.strip() for c in r)]
    except OSError as exc:
        raise DesignError(f"--csv {path}: {exc.strerror or exc}") from None
    if len(table) < 2:
        raise DesignError(f"--csv {path}: expected a header of parameter names and a row")
    names = _unique([_name(k, f"--csv {path}, header") for k in table[0]], f"--csv {path}")
    rows = []
    for i, r in enumerate(table[1:], start=2):
        if len(r) != len(names):
            raise DesignError(f"--csv {path}, line {i}: {len(r)} values for {len(names)} "
                              "parameters")
        rows.append({n: parse_value(v, f"--csv {path}, line {i}") for n, v in zip(names, r)})
    return Design(names, tuple(rows), "csv")
