"""Running a scene: ``run_scene`` picks the master the scene names (``algorithm``) as fmpy's
``simulate_fmu`` picks its interface: the fixed-step co-simulation master
(``fixed_step``: "gauss-seidel", "jacobi", "delayed-jacobi") or the monolithic
Model Exchange master (``monolithic``: "monolithic"). Neither master imports the other; both
build on ``plan`` (the checked scene and its wiring), ``units`` and ``result``.

Also offers ``print_progress`` and re-exports ``MasterError`` and ``Result``, the names a
caller of ``run_scene`` needs.
"""
from __future__ import annotations

import sys
from typing import Any, Callable

from .result import Result
from .scene import Scene
from .units import MasterError

__all__ = ["MasterError", "Result", "run_scene", "print_progress"]


def run_scene(scene: Scene, progress: Callable[[float], None] | None = None,
              units: list[Any] | None = None) -> Result:
    """Run a scene with the master its ``algorithm`` names; ``units`` may be given to the
    fixed-step master (tests inject Python units)."""
    if scene.algorithm == "monolithic":
        from .monolithic import run_monolithic

        if units is not None:
            raise MasterError("the monolithic master makes its own (model-exchange) units")
        return run_monolithic(scene, progress)
    from .fixed_step import run_fixed_step

    return run_fixed_step(scene, progress, units)


def print_progress(label: str) -> Callable[[float], None]:
    """A progress callback that writes '  label  45 %' to stderr."""
    def cb(frac: float) -> None:
        sys.stderr.write(f"\r  {label}: {100 * frac:5.1f} %")
        if frac >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()
    return cb
