"""Parent side of the FMI fuzzer: the FMU under test (read from its .fmu) and a worker
process (tests/fuzz_worker.py) that runs call sequences on it, reused for many sequences
and restarted when it dies or hangs. No tests here.

A crash (the worker dies: segfault, abort, an AddressSanitizer report) and a hang (no
answer within the bound) are outcomes of the sequence, with the worker's stderr.
"""
from __future__ import annotations

import collections
import functools
import json
import os
import selectors
import subprocess
import sys
import tempfile
import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fmu_host import libasan

WORKER = Path(__file__).with_name("fuzz_worker.py")


@dataclass(frozen=True)
class Var:
    vr: int
    name: str
    type: str            # "r", "i", "b", "s"
    causality: str       # input, output, parameter, calculatedParameter, local, ...
    variability: str     # constant, fixed, tunable, discrete, continuous
    start: Any           # the start value of the modelDescription (None if absent)


@dataclass
class FMU:
    """An FMU under test: what the fuzzer needs from its modelDescription."""
    name: str            # modelIdentifier
    path: Path
    guid: str
    variables: list[Var]
    categories: list[str]
    has_me: bool
    can_interpolate_inputs: bool
    max_output_derivative_order: int
    provides_directional_derivative: bool
    binary: Path = Path()
    n_states: int = 0            # model exchange: continuous states, event indicators
    n_indicators: int = 0

    def var(self, name: str) -> Var:
        for v in self.variables:
            if v.name == name:
                return v
        raise KeyError(f"{self.name} has no variable {name!r} (the fuzzer's rules name it)")

    @functools.cached_property
    def by_vr(self) -> dict[tuple[str, int], Var]:
        return {(v.type, v.vr): v for v in self.variables}


def fmu_path(name: str, asan: bool = False) -> Path:
    """build/<name>.fmu, or the sanitizer build build/asan/<name>.fmu."""
    from contarm.paths import build_dir
    return build_dir() / ("asan" if asan else "") / f"{name}.fmu"


def load_fmu(path: Path, workdir: Path) -> FMU:
    """Reads the modelDescription and extracts the linux64 binary into a new directory in
    workdir (never over a binary that a worker may have loaded)."""
    from fmpy import read_model_description

    md = read_model_description(str(path))
    cs = md.coSimulation
    types = {"Real": "r", "Integer": "i", "Boolean": "b", "String": "s", "Enumeration": "i"}
    variables = []
    for v in md.modelVariables:
        start: Any = v.start
        if start is not None:
            start = float(start) if v.type == "Real" else (
                (start in ("true", "1", True)) if v.type == "Boolean" else
                int(start) if v.type in ("Integer", "Enumeration") else start)
        variables.append(Var(v.valueReference, v.name, types[v.type], v.causality,
                             v.variability, start))
    fmu = FMU(cs.modelIdentifier, path, md.guid, variables, list(md.logCategories or []),
              md.modelExchange is not None, bool(cs.canInterpolateInputs),
              int(cs.maxOutputDerivativeOrder or 0), bool(cs.providesDirectionalDerivative))
    binary = f"binaries/linux64/{cs.modelIdentifier}.so"
    workdir.mkdir(parents=True, exist_ok=True)
    unpacked = Path(tempfile.mkdtemp(prefix=cs.modelIdentifier + "-", dir=workdir))
    with zipfile.ZipFile(path) as z:
        z.extract(binary, unpacked)
    fmu.binary = unpacked / binary
    fmu.n_states = int(md.numberOfContinuousStates or 0)
    fmu.n_indicators = int(md.numberOfEventIndicators or 0)
    # fmpy gives Category objects; keep the names
    fmu.categories = [getattr(c, "name", c) for c in fmu.categories]
    return fmu


@dataclass
class Outcome:
    """What became of one sequence: its call records, or a crash or hang."""
    calls: list[dict[str, Any]] | None
    crashed: bool = False
    hung: bool = False
    detail: str = ""
    seconds: float = 0.0


@dataclass
class Stats:
    """Counts over every sequence a worker ran (for the long run's summary)."""
    sequences: int = 0
    calls: int = 0
    crashes: int = 0
    hangs: int = 0
    seconds: float = 0.0
    statuses: dict[str, collections.Counter[str]] = field(
        default_factory=lambda: collections.defaultdict(collections.Counter))

    def add(self, out: Outcome) -> None:
        self.sequences += 1
        self.seconds += out.seconds
        self.crashes += out.crashed
        self.hangs += out.hung
        for c in out.calls or []:
            if c["fn"] in ("skip", "peek"):
                continue
            self.calls += 1
            st = c["st"]
            label = ("null" if c.get("null") else "instance") if c["fn"] == "fmi2Instantiate" \
                else "-" if st is None else STATUS_NAMES.get(st, str(st))
            self.statuses[c["fn"]][label] += 1


STATUS_NAMES = {0: "OK", 1: "Warning", 2: "Discard", 3: "Error", 4: "Fatal", 5: "Pending"}


class Worker:
    """A worker process for one FMU binary; asan: preload libasan (the binary must then
    be a sanitizer build)."""

    def __init__(self, fmu: FMU, asan: bool = False) -> None:
        self.fmu = fmu
        self.asan = asan
        self.stats = Stats()
        self.proc: subprocess.Popen[bytes] | None = None
        self.restarts = 0

    def _start(self) -> None:
        env = dict(os.environ)
        if self.asan:
            env.update(LD_PRELOAD=libasan(),
                       ASAN_OPTIONS="detect_leaks=0:halt_on_error=1:verify_asan_link_order=0")
        self.stderr = tempfile.TemporaryFile()
        self.proc = subprocess.Popen([sys.executable, "-X", "faulthandler", str(WORKER), str(self.fmu.binary),
                                      self.fmu.guid], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=self.stderr, env=env)

    def _stop(self) -> str:
        """Kills the process (if alive); returns the tail of its stderr."""
        assert self.proc is not None
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()
        self.stderr.seek(0)
        tail = self.stderr.read()[-6000:].decode("utf-8", "replace")
        self.stderr.close()
        self.proc = None
        return tail

    def run(self, ops: list[list[Any]], timeout: float) -> Outcome:
        if self.proc is None:
            self._start()
        assert self.proc is not None and self.proc.stdin and self.proc.stdout
        t0 = time.perf_counter()
        try:
            self.proc.stdin.write((json.dumps({"ops": ops}) + "\n").encode())
            self.proc.stdin.flush()
        except BrokenPipeError:
            pass
        line, eof = self._read_line(timeout)
        dt = time.perf_counter() - t0
        if line is None:
            hung = not eof
            try:
                code = self.proc.wait(timeout=0.1 if hung else 10)
            except subprocess.TimeoutExpired:
                code = None
            detail = self._stop()
            self.restarts += 1
            out = Outcome(None, crashed=not hung, hung=hung, seconds=dt,
                          detail=(f"no answer within {timeout} s" if hung
                                  else f"worker died (exit code {code})") + "\n" + detail)
        else:
            out = Outcome(json.loads(line)["calls"], seconds=dt)
        self.stats.add(out)
        return out

    def _read_line(self, timeout: float) -> tuple[bytes | None, bool]:
        """(the answer line or None, whether the worker closed its output)."""
        assert self.proc is not None and self.proc.stdout
        fd = self.proc.stdout.fileno()
        sel = selectors.DefaultSelector()
        sel.register(fd, selectors.EVENT_READ)
        buf = b""
        deadline = time.monotonic() + timeout
        try:
            while not buf.endswith(b"\n"):
                left = deadline - time.monotonic()
                if left <= 0 or not sel.select(left):
                    return None, False
                chunk = os.read(fd, 1 << 20)
                if not chunk:
                    return None, True
                buf += chunk
        finally:
            sel.close()
        return buf, False

    def close(self) -> None:
        if self.proc is not None:
            assert self.proc.stdin
            self.proc.stdin.close()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
            self._stop()
