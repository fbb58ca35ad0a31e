"""Input signals of a scene: step, ramp, piecewise-constant table, sum of sines, constant.

Each signal is a frozen dataclass with ``value(t)`` and ``derivative(t)`` (the right derivative,
used for first-order input extrapolation). Conventions at a switching time: right-continuous
(a step at t0 already has its new value at t0).
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from typing import Union


@dataclass(frozen=True)
class Constant:
    level: float = 0.0

    def value(self, t: float) -> float:
        return self.level

    def derivative(self, t: float) -> float:
        return 0.0


@dataclass(frozen=True)
class Step:
    """``before`` for t < t0, ``after`` for t >= t0."""

    t0: float = 0.0
    before: float = 0.0
    after: float = 1.0

    def value(self, t: float) -> float:
        return self.after if t >= self.t0 else self.before

    def derivative(self, t: float) -> float:
        return 0.0


@dataclass(frozen=True)
class Ramp:
    """``offset + slope*(t - t0)`` for t0 <= t < t1, ``offset`` before t0, and after t1 the
    value ``after`` (default: held at the end value of the ramp)."""

    slope: float = 1.0
    t0: float = 0.0
    t1: float = math.inf
    offset: float = 0.0
    after: float | None = None

    def value(self, t: float) -> float:
        if t < self.t0:
            return self.offset
        if t >= self.t1:
            if self.after is not None:
                return self.after
            return self.offset + self.slope * (self.t1 - self.t0)
        return self.offset + self.slope * (t - self.t0)

    def derivative(self, t: float) -> float:
        return self.slope if self.t0 <= t < self.t1 else 0.0


@dataclass(frozen=True)
class Table:
    """Piecewise constant: ``values[j]`` on ``[times[j], times[j+1])``; ``values[0]`` before
    ``times[0]``; the last value held. ``times`` strictly increasing."""

    times: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.times) != len(self.values) or not self.times:
            raise ValueError("table: times and values must be non-empty and of equal length")
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ValueError("table: times must be strictly increasing")

    def value(self, t: float) -> float:
        j = bisect.bisect_right(self.times, t) - 1
        return self.values[max(j, 0)]

    def derivative(self, t: float) -> float:
        return 0.0


@dataclass(frozen=True)
class Sines:
    """``offset + sum_j amplitudes[j]*sin(2*pi*frequencies[j]*t + phases[j])``."""

    amplitudes: tuple[float, ...]
    frequencies: tuple[float, ...]
    phases: tuple[float, ...] = ()
    offset: float = 0.0

    def __post_init__(self) -> None:
        if len(self.amplitudes) != len(self.frequencies):
            raise ValueError("sines: amplitudes and frequencies must have equal length")
        if self.phases and len(self.phases) != len(self.amplitudes):
            raise ValueError("sines: phases must be empty or as long as amplitudes")

    def _phases(self) -> tuple[float, ...]:
        return self.phases or (0.0,) * len(self.amplitudes)

    def value(self, t: float) -> float:
        return self.offset + sum(a * math.sin(2 * math.pi * f * t + p) for a, f, p in
                                 zip(self.amplitudes, self.frequencies, self._phases()))

    def derivative(self, t: float) -> float:
        return sum(a * 2 * math.pi * f * math.cos(2 * math.pi * f * t + p) for a, f, p in
                   zip(self.amplitudes, self.frequencies, self._phases()))


Signal = Union[Constant, Step, Ramp, Table, Sines]

SIGNAL_TYPES: dict[str, type] = {
    "constant": Constant, "step": Step, "ramp": Ramp, "table": Table, "sines": Sines,
}
