"""Short runs of two scenes for the picture tests (tests/test_viz_*.py), made once per session
into a scratch directory as ``python -m contarm run`` makes them (CSV and arm.json)."""
from __future__ import annotations

import atexit
import dataclasses
import functools
import shutil
import tempfile
from pathlib import Path
from typing import Any

from contarm import paths
from contarm.cosim.master import run_scene
from contarm.cosim.scene import Scene, load_scene
from contarm.viz.record import with_shape_record, write_arm_json

SCRATCH = Path(tempfile.mkdtemp(prefix="contarm_viz_"))
atexit.register(shutil.rmtree, SCRATCH, True)
STOP = {"arm3_scurve": 1.0, "fig5_air": 0.6, "fig7_monolithic": 0.4}


@functools.lru_cache(maxsize=None)
def scene_run(name: str) -> tuple[Scene, Any, Path]:
    """(scene, result, run directory) of scene ``name`` to STOP[name] s."""
    scene = with_shape_record(load_scene(paths.scene_file(name)))
    scene = dataclasses.replace(scene, stop_time=STOP[name])
    result = run_scene(scene)
    d = SCRATCH / name
    result.write_csv(d / f"{name}.csv")
    write_arm_json(scene, d)
    return scene, result, d
