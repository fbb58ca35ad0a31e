"""What a run returns: ``Result``, the recorded time series (and the solver's counts)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..atomic import atomic_path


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
