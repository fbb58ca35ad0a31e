"""Where the runs of a sweep or a fit happen: a Dask cluster, or this process.

``open_executor`` gives an ``Executor`` on

- a ``LocalCluster`` of ``workers`` single-threaded worker *processes* (the default: one per
  core). An FMU instance is not shared between threads, and the master's loop is Python
  code that holds the GIL, so processes are what scales (and the workers' statistical
  profiler is off: it takes the GIL every 10 ms);
- a ``LocalCluster`` of one process with ``workers`` threads (``threads=True``: only for the
  comparison of ``bench sweep``);
- an existing cluster, by the address of its scheduler (``scheduler="tcp://host:8786"``);
- this process, without Dask (``workers=0``).

On a cluster, two kinds of worker plugin do the per-worker work once:

- ``FMUFile`` (one per FMU file, named by its SHA-256): carries the file's bytes, so that the
  workers need not share a file system with the client; its ``setup`` writes the file into a
  temporary directory and extracts it (``contarm.cosim.fmu.extracted``) once per worker;
- ``Pools``: one ``runner.Pool`` per worker thread, so that each keeps its FMU instances
  between tasks; ``teardown`` frees them.

A task is a batch of runs (``run_batch``): many short runs per task keep the scheduler's
overhead per run small. ``Executor.map`` runs batches and yields each batch's rows as it
completes; a batch whose worker died is split into single runs and retried, and a run that
kills its worker on its own becomes a row with status ``crashed``.
"""
from __future__ import annotations

import hashlib
import logging
import os
import shutil
import tempfile
import threading
import uuid
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator, Sequence

from dask.distributed import WorkerPlugin

from ..cosim.fmu import extracted
from ..cosim.scene import Scene
from .runner import CRASHED, Pool, Value, run_row

Batch = list[tuple[int, dict[str, Value]]]     # (run id, overrides)


class ClusterError(RuntimeError):
    """The cluster's workers cannot run our tasks (contarm missing there, say)."""
POOLS = "contarm-pools"


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:24]


def fmu_plugin_name(digest: str) -> str:
    return f"contarm-fmu-{digest}"


class FMUFile(WorkerPlugin):
    """Worker plugin: one FMU file, copied to the worker and extracted there once."""

    def __init__(self, filename: str, data: bytes) -> None:
        self.filename = filename
        self.data = data
        self.name = fmu_plugin_name(_digest(data))
        self.path: Path | None = None
        self._dir: str | None = None

    def setup(self, worker: Any = None) -> None:
        self._dir = tempfile.mkdtemp(prefix="contarm_worker_fmu_")
        self.path = Path(self._dir) / self.filename
        self.path.write_bytes(self.data)
        extracted(self.path)                   # unzip once, now, not in the first task

    def teardown(self, worker: Any = None) -> None:
        if self._dir is not None:
            shutil.rmtree(self._dir, ignore_errors=True)


class Pools(WorkerPlugin):
    """Worker plugin: one runner.Pool per thread and reuse mode, freed at teardown."""

    name = POOLS

    def setup(self, worker: Any = None) -> None:
        # made here, on the worker: locks and thread-locals do not travel
        self._all: list[Pool] = []
        self._lock = threading.Lock()
        self._local = threading.local()

    def pool(self, reuse: str) -> Pool:
        mine: dict[str, Pool] = self._local.__dict__.setdefault("pools", {})
        if reuse not in mine:
            mine[reuse] = Pool(reuse)
            with self._lock:
                self._all.append(mine[reuse])
        return mine[reuse]

    def teardown(self, worker: Any = None) -> None:
        with self._lock:
            for p in self._all:
                p.close()
            self._all.clear()


@dataclass(frozen=True)
class RunSpec:
    """What every run of a task shares: the scene, whether to keep the series, the reuse
    mode, and the digests of the scene's FMU files (client path -> digest)."""

    scene: Scene
    series: bool = False
    reuse: str = "reset"
    fmus: dict[Path, str] = field(default_factory=dict)


def run_batch(spec: RunSpec, batch: Batch) -> list[dict[str, Any]]:
    """The task: the runs of a batch on this worker thread's pool, one row each."""
    from dask.distributed import get_worker

    worker = get_worker()
    pools: Pools = worker.plugins[POOLS]  # type: ignore[assignment]
    files: dict[Path, FMUFile] = {p: worker.plugins[fmu_plugin_name(d)]  # type: ignore[misc]
                                  for p, d in spec.fmus.items()}
    local = {p: f.path for p, f in files.items() if f.path is not None}
    pool = pools.pool(spec.reuse)
    return [run_row(pool, spec.scene, run, sets, spec.series, local) for run, sets in batch]


def crashed_row(run: int, overrides: dict[str, Value], exc: BaseException) -> dict[str, Any]:
    """The row of a run whose worker died under it (its other columns stay empty)."""
    return {"run": run, **overrides, "status": CRASHED,
            "message": f"the worker died during this run ({type(exc).__name__}: {exc})"}


class Executor:
    """Runs batches on a Dask client's workers, or in this process (``client=None``)."""

    def __init__(self, client: Any | None = None, reuse: str = "reset",
                 description: str = "this process") -> None:
        self.client = client
        self.reuse = reuse
        self.description = description
        self._shipped: set[str] = set()
        self._pools = False
        self._local = Pool(reuse) if client is None else None
        self.workers = 1 if client is None else max(1, self._count_workers())

    def _count_workers(self) -> int:
        assert self.client is not None
        info = self.client.scheduler_info()
        return sum(w.get("nthreads", 1) for w in info.get("workers", {}).values())

    def spec(self, scene: Scene, series: bool = False) -> RunSpec:
        """The RunSpec of a scene; on a cluster, its FMU files are shipped to the workers
        (once per file and executor)."""
        if self.client is None:
            return RunSpec(scene, series, self.reuse)
        try:
            return self._ship(scene, series)
        except Exception as exc:
            if "No module named 'contarm" not in str(exc):
                raise
            raise ClusterError(f"the workers of {self.description} cannot import contarm "
                               f"({exc}): install this version of contarm on them (pip "
                               "install <checkout>); the FMUs are shipped, the package is "
                               "not") from None

    def _ship(self, scene: Scene, series: bool) -> RunSpec:
        assert self.client is not None
        if not self._pools:
            self.client.register_plugin(Pools())
            self._pools = True
        fmus: dict[Path, str] = {}
        for u in scene.units:
            if u.fmu is None:
                continue
            data = u.fmu.read_bytes()
            digest = _digest(data)
            if digest not in self._shipped:
                self.client.register_plugin(FMUFile(u.fmu.name, data))
                self._shipped.add(digest)
            fmus[u.fmu] = digest
        return RunSpec(scene, series, self.reuse, fmus)

    def map(self, jobs: Sequence[tuple[RunSpec, Batch]]) -> Iterator[list[dict[str, Any]]]:
        """Run every (spec, batch); yield each batch's rows as it completes (any order)."""
        if self.client is None:
            assert self._local is not None
            for spec, batch in jobs:
                yield [run_row(self._local, spec.scene, r, s, spec.series) for r, s in batch]
            return
        from dask.distributed import as_completed

        client = self.client

        def submit(spec: RunSpec, batch: Batch) -> Any:
            fut = client.submit(run_batch, spec, batch, pure=False,
                                key=f"contarm-runs-{batch[0][0]}-{uuid.uuid4().hex[:8]}")
            todo[fut.key] = (spec, batch, fut)
            return fut

        todo: dict[str, tuple[RunSpec, Batch, Any]] = {}     # key -> what it runs, future
        pending = as_completed([submit(s, b) for s, b in jobs])
        try:
            for fut in pending:
                spec, batch, _ = todo.pop(fut.key)
                if fut.status == "finished":
                    yield fut.result()
                    continue
                try:
                    exc = fut.exception()
                except Exception as e:          # cancelled: there is no exception to fetch
                    exc = e
                if len(batch) > 1:       # find the run that kills its worker: one per task
                    for item in batch:
                        pending.add(submit(spec, [item]))
                else:
                    yield [crashed_row(batch[0][0], batch[0][1], exc)]
        finally:                         # interrupted (Ctrl-C, an error): stop the rest
            if todo:
                client.cancel([f for _, _, f in todo.values()])

    def run(self, jobs: Sequence[tuple[RunSpec, dict[str, Value]]]) -> list[dict[str, Any]]:
        """One run per (spec, overrides), each its own task; the rows in the order given."""
        rows: dict[int, dict[str, Any]] = {}
        for batch_rows in self.map([(s, [(i, o)]) for i, (s, o) in enumerate(jobs)]):
            for r in batch_rows:
                rows[r["run"]] = r
        return [rows[i] for i in range(len(jobs))]

    def close(self) -> None:
        if self._local is not None:
            self._local.close()


@contextmanager
def open_executor(workers: int | None = None, scheduler: str | None = None,
                  threads: bool = False, reuse: str = "reset") -> Iterator[Executor]:
    """An Executor on a new LocalCluster (``workers`` processes, default: one per core; or
    one process of ``workers`` threads), on the cluster at ``scheduler``, or in this
    process (``workers=0``); the cluster is closed afterwards."""
    if scheduler is None and workers == 0:
        ex = Executor(None, reuse)
        try:
            yield ex
        finally:
            ex.close()
        return
    import dask
    from dask.distributed import Client, LocalCluster

    cluster = None
    if scheduler is not None:
        client = Client(scheduler)
        where = f"the cluster at {scheduler}"
    else:
        n = workers or os.cpu_count() or 1
        # the workers' statistical profiler samples the task thread every 10 ms and takes
        # the GIL from the master's loop each time (about 20 % longer sweeps with it on)
        with dask.config.set({"distributed.worker.profile.enabled": False}):
            if threads:
                cluster = LocalCluster(n_workers=1, threads_per_worker=n, processes=False,
                                       dashboard_address=":0", silence_logs=logging.ERROR)
                where = f"a local cluster of 1 process with {n} threads"
            else:
                cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", silence_logs=logging.ERROR)
                where = f"a local cluster of {n} single-threaded worker processes"
        client = Client(cluster)
    try:
        yield Executor(client, reuse, where)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
