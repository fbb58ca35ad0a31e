"""A run's directory read back for pictures: ``OUT_DIR/<scene>.csv`` and ``OUT_DIR/arm.json``.

``load_run(OUT_DIR)`` gives the time, every recorded column by name (units dropped from the
CSV header), the arm's sections and the names of its length, reference and tip-target
columns (``contarm.viz.record``), and computes shapes at chosen instants.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..model.params import ArmParams
from .record import ARM_JSON, read_arm_json
from .shape import ArmShape, arm_shape

FloatArray = NDArray[np.float64]


class RunDataError(ValueError):
    """A run directory lacks what a picture of the arm needs (the message says what)."""


@dataclass
class Run:
    directory: Path
    scene: str
    title: str
    time: FloatArray
    columns: dict[str, FloatArray]
    units: dict[str, str]
    sections: list[ArmParams]
    l_names: list[str]
    l_ref_names: list[str] | None = None
    p_ref_names: list[str] | None = None
    p_tip_names: list[str] = field(default_factory=list)
    plots: list[dict[str, Any]] = field(default_factory=list)   # the scene's time panels

    @property
    def n_sections(self) -> int:
        return len(self.sections)

    def column(self, name: str) -> FloatArray:
        return self.columns[name]

    def lengths(self, names: list[str] | None = None) -> FloatArray:
        """(T, 3N) the recorded l (or the columns ``names``)."""
        return np.column_stack([self.columns[n] for n in (names or self.l_names)])

    def indices_at(self, times: Any) -> NDArray[np.intp]:
        """The recorded samples nearest to each of ``times``."""
        t = np.asarray(times, dtype=float)
        k = np.clip(np.searchsorted(self.time, t), 1, len(self.time) - 1)
        left = np.abs(self.time[k - 1] - t) <= np.abs(self.time[k] - t)
        return np.where(left, k - 1, k)

    def shape_at(self, index: Any, n_points: int = 21) -> ArmShape:
        """The arm's shape at the samples ``index`` (an int or an array of them)."""
        return arm_shape(self.sections, self.lengths()[np.atleast_1d(index)], n_points)

    def reference_shape_at(self, index: Any, n_points: int = 21) -> ArmShape | None:
        """The shape the joint references command, where the scene has them."""
        if not self.l_ref_names or any(n not in self.columns for n in self.l_ref_names):
            return None
        return arm_shape(self.sections, self.lengths(self.l_ref_names)[np.atleast_1d(index)],
                         n_points)

    def tip_target(self) -> FloatArray | None:
        """(T, 3) the tip target p_ref, where recorded."""
        if not self.p_ref_names or any(n not in self.columns for n in self.p_ref_names):
            return None
        return self.lengths(self.p_ref_names)


def read_csv(path: Path) -> tuple[FloatArray, dict[str, FloatArray], dict[str, str]]:
    """(time, {name: column}, {name: unit}) of a CSV that Result.write_csv wrote."""
    head = path.read_text().split("\n", 1)[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    names, units = [], {}
    for h in head:
        name, _, unit = h.partition(" [")
        names.append(name)
        units[name] = unit.rstrip("]")
    cols = {n: data[:, k] for k, n in enumerate(names)}
    return cols.pop("time"), cols, units


def load_run(directory: Path) -> Run:
    """The run in ``directory`` (what ``python -m contarm run`` wrote)."""
    directory = Path(directory)
    if not (directory / ARM_JSON).exists():
        raise RunDataError(f"{directory}: no {ARM_JSON} (written by `python -m contarm run` "
                           "for a scene with an arm; run the scene again)")
    info = read_arm_json(directory)
    csv = directory / f"{info['scene']}.csv"
    if not csv.exists():
        raise RunDataError(f"{csv}: missing (run the scene again)")
    time, cols, units = read_csv(csv)
    missing = [n for n in info["l"] if n not in cols]
    if missing:
        raise RunDataError(f"{csv}: lacks {', '.join(missing)} (run the scene again)")
    return Run(directory, info["scene"], info.get("title", ""), time, cols, units,
               info["sections"], info["l"], info.get("l_ref"), info.get("p_ref"),
               info.get("p_tip", []), info.get("plots", []))
