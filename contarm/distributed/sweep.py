"""Parameter sweeps: many runs of one scene, each with its own ``--set`` overrides, into one
Parquet file.

``sweep(scene, design, out, executor)`` runs every row of a ``design.Design`` that ``out``
does not hold yet and writes ``out``: one row per run with

- ``run`` (the row of the design), the varied parameters (one column each);
- ``status`` (``ok``, ``discard``, ``error``, ``invalid``, ``crashed``) and ``message`` (the
  FMU's or the master's words for a failure, "" for ``ok``);
- ``wall_time`` [s] (the run on its worker), ``steps``, ``halvings``, ``worker`` and
  ``instance_run`` (how many runs that worker's FMU instance has done: 1 is a new one);
- every step metric of the scene, ``<variable>.<metric>`` (NaN when the run failed or the
  variable made no step);
- with ``series=True``, ``series.time`` and ``series.<variable>``: the recorded series.

The file's schema metadata (``contarm.sweep``) names the scene, the fixed overrides, the stop
time and the varied parameters. While the sweep runs, each finished batch is written at once
to ``<out>.parts/``; at the end (also after Ctrl-C) the parts and an earlier ``out`` are merged
into ``out``. A sweep started again with the same ``out`` (and the same design) reads what is
there and runs only the rest; one with a different design or scene is refused.
"""
from __future__ import annotations

import json
import math
import os
import shutil
import sys
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ..cosim.plan import check_scene, unit_tables
from ..cosim.scene import Scene, with_parameters
from .cluster import Batch, Executor
from .design import Design
from .runner import STATUSES, metric_columns, series_columns

META_KEY = b"contarm.sweep"


class SweepError(ValueError):
    """The output file holds another sweep, or cannot be read."""


@dataclass(frozen=True)
class SweepResult:
    path: Path
    runs: int                          # rows in the file
    skipped: int                       # rows that were there before this call
    counts: dict[str, int]             # status -> rows
    wall_time: float                   # [s] of this call
    plots: list[Path] = field(default_factory=list)


def _param_type(design: Design, name: str) -> pa.DataType:
    vals = [r[name] for r in design.rows]
    return pa.bool_() if all(isinstance(v, bool) for v in vals) else pa.float64()


def sweep_schema(scene: Scene, design: Design, series: bool, sets: dict[str, Any],
                 ) -> pa.Schema:
    """The columns of a sweep's file, with its metadata."""
    fields = [pa.field("run", pa.int64())]
    fields += [pa.field(n, _param_type(design, n)) for n in design.names]
    fields += [pa.field("status", pa.string()), pa.field("message", pa.string()),
               pa.field("wall_time", pa.float64()), pa.field("steps", pa.int64()),
               pa.field("halvings", pa.int64()), pa.field("worker", pa.string()),
               pa.field("instance_run", pa.int64())]
    fields += [pa.field(c, pa.float64()) for c in metric_columns(scene)]
    if series:
        fields += [pa.field(c, pa.list_(pa.float64())) for c in series_columns(scene)]
    meta = {"scene": scene.name, "scene_file": str(scene.path), "stop_time": scene.stop_time,
            "sets": sets, "parameters": list(design.names), "design": design.kind,
            "runs": len(design.rows), "series": series}
    return pa.schema(fields, metadata={META_KEY: json.dumps(meta).encode()})


def rows_table(rows: list[dict[str, Any]], schema: pa.Schema) -> pa.Table:
    """Rows (dicts, as run_row makes them) as a table of ``schema``; a missing float is
    NaN, any other missing value null."""
    cols = []
    for f in schema:
        if pa.types.is_floating(f.type):
            vals: list[Any] = [math.nan if r.get(f.name) is None else r[f.name] for r in rows]
        elif pa.types.is_list(f.type):
            vals = [None if r.get(f.name) is None else np.asarray(r[f.name]) for r in rows]
        else:
            vals = [r.get(f.name) for r in rows]
        cols.append(pa.array(vals, type=f.type))
    return pa.Table.from_arrays(cols, schema=schema)


def sweep_metadata(table_or_schema: pa.Table | pa.Schema) -> dict[str, Any]:
    raw = (table_or_schema.schema.metadata if isinstance(table_or_schema, pa.Table)
           else table_or_schema.metadata) or {}
    if META_KEY not in raw:
        raise SweepError("not a sweep file (no contarm.sweep metadata)")
    return dict(json.loads(raw[META_KEY]))


def read_results(path: Path) -> pa.Table:
    """A sweep's Parquet file."""
    try:
        return pq.read_table(path)
    except (OSError, pa.ArrowException) as exc:
        raise SweepError(f"{path}: cannot read it as Parquet ({exc})") from None


def parts_dir(out: Path) -> Path:
    return out.with_name(out.name + ".parts")


def _stored(out: Path) -> list[pa.Table]:
    """The finished file and the parts of an interrupted run, oldest first."""
    tables = [read_results(out)] if out.exists() else []
    d = parts_dir(out)
    if d.is_dir():
        tables += [read_results(p) for p in sorted(d.glob("part-*.parquet"))]
    return tables


def same_value(a: Any, b: Any) -> bool:
    """``a == b``, where NaN equals NaN (also inside lists and dicts): a design or an
    override may hold NaN, and a resumed sweep must recognise its own rows."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_value(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same_value(x, y) for x, y in zip(a, b))
    return bool(a == b)


def _check_same(tables: list[pa.Table], schema: pa.Schema, design: Design, out: Path
                ) -> set[int]:
    """The runs already done; SweepError when ``out`` holds another sweep."""
    want = sweep_metadata(schema)
    done: set[int] = set()
    for t in tables:
        have = sweep_metadata(t)
        for key in ("scene", "stop_time", "sets", "parameters", "series", "runs"):
            if not same_value(have.get(key), want.get(key)):
                raise SweepError(f"{out} holds another sweep ({key}: {have.get(key)!r} there, "
                                 f"{want.get(key)!r} here); give another --out or remove it")
        runs = t.column("run").to_pylist()
        for name in design.names:
            for run, v in zip(runs, t.column(name).to_pylist()):
                if run >= len(design.rows) or not same_value(design.rows[run][name], v):
                    raise SweepError(f"{out} holds another sweep (run {run}: {name} = {v!r} "
                                     "there); give another --out or remove it")
        done.update(runs)
    return done


def _write_atomic(table: pa.Table, path: Path) -> None:
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, path)


def merge(out: Path, schema: pa.Schema) -> pa.Table:
    """Merge ``out`` and its parts into ``out`` (sorted by run, each run once)."""
    tables = [t.cast(schema) for t in _stored(out)]
    table = pa.concat_tables(tables) if tables else schema.empty_table()
    table = table.sort_by("run")
    runs = table.column("run").to_numpy()
    _, first = np.unique(runs, return_index=True)
    if len(first) != len(runs):
        table = table.take(pa.array(np.sort(first)))
    out.parent.mkdir(parents=True, exist_ok=True)
    _write_atomic(table, out)
    shutil.rmtree(parts_dir(out), ignore_errors=True)
    return table


def check_names(scene: Scene, design: Design) -> None:
    """Every varied parameter is a parameter of its unit (MasterError, SceneError if not),
    before any run is started."""
    probe = with_parameters(scene, design.rows[0])
    check_scene(probe, unit_tables(probe)[1])


def auto_batch(n: int, workers: int) -> int:
    """Runs per task: about eight tasks per worker, at most 50 runs each."""
    return max(1, min(50, math.ceil(n / (8 * max(1, workers)))))


def sweep(scene: Scene, design: Design, out: Path, executor: Executor, *,
          series: bool = False, batch: int | None = None, sets: dict[str, Any] | None = None,
          progress: bool = True, plots: bool = True) -> SweepResult:
    """Run the rows of ``design`` that ``out`` lacks; write ``out`` (see the module's
    docstring). ``scene`` already carries the fixed overrides ``sets`` (recorded in the
    metadata) and the stop time."""
    from tqdm import tqdm

    t0 = time.perf_counter()
    sets = dict(sets or {})
    schema = sweep_schema(scene, design, series, sets)
    done = _check_same(_stored(out), schema, design, out)
    check_names(scene, design)
    todo = [(i, row) for i, row in enumerate(design.rows) if i not in done]
    size = batch or auto_batch(len(todo), executor.workers)
    spec = executor.spec(scene, series) if todo else None      # ships the FMUs
    jobs: list[tuple[Any, Batch]] = [(spec, todo[k:k + size])
                                     for k in range(0, len(todo), size)]
    d = parts_dir(out)
    bar = tqdm(total=len(design.rows), initial=len(done), unit="run", desc=scene.name,
               disable=not progress or not todo, file=sys.stderr, dynamic_ncols=True)
    try:
        for rows in executor.map(jobs):
            d.mkdir(parents=True, exist_ok=True)
            _write_atomic(rows_table(rows, schema),
                          d / f"part-{rows[0]['run']:08d}-{uuid.uuid4().hex[:8]}.parquet")
            bar.update(len(rows))
    finally:
        bar.close()
        table = merge(out, schema)
    status = table.column("status").to_pylist()
    counts = {s: status.count(s) for s in STATUSES if s in status}
    figs: list[Path] = []
    if plots and table.num_rows:
        from .sweep_plots import summary_plots
        figs = summary_plots(table, design, scene, out)
    return SweepResult(out, table.num_rows, len(done), counts, time.perf_counter() - t0, figs)
