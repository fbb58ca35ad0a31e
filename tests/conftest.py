"""Shared fixtures: the C core's binding, and random states of the arm."""
from __future__ import annotations

import os
import shutil
import tempfile

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

from contarm.model.params import ArmParams
from contarm.model.twin import bend_offsets as _bend

# the measured tables (and figures) that commands write go to a scratch directory, never docs/
# (the environment reaches the subprocesses of the command-line tests too)
RESULTS_SCRATCH = tempfile.mkdtemp(prefix="contarm_results_")
os.environ["CONTARM_RESULTS_DIR"] = RESULTS_SCRATCH
os.environ["CONTARM_FIGURES_DIR"] = RESULTS_SCRATCH


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    shutil.rmtree(RESULTS_SCRATCH, ignore_errors=True)


# On CI (a fresh clone, set up by scripts/setup.sh alone) a skip means that setup did not
# install something a test needs: it fails instead, so that a tool installed by hand on a
# developer's machine cannot hide a missing install step (docs/testing.md). Skips that no
# install can remove (the processor, a run that is itself the sanitizer run) say so by a
# reason that starts with one of these words.
SKIP_REASONS_ALLOWED_ON_CI = ("hardware:", "nested run:")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo):  # type: ignore[type-arg]
    outcome = yield
    report = outcome.get_result()
    if not report.skipped or os.environ.get("CI", "").lower() not in ("true", "1"):
        return
    if os.environ.get("CONTARM_ASAN") == "1" or os.environ.get("CONTARM_NESTED_PYTEST") == "1":
        return  # a pytest run started by a test: its skips are the outer test's business
    reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
    reason = reason.removeprefix("Skipped: ")
    if not reason.startswith(SKIP_REASONS_ALLOWED_ON_CI):
        report.outcome = "failed"
        report.longrepr = (f"skipped on CI ({reason}): scripts/setup.sh must install what every "
                           "test needs on a fresh machine")


# Hypothesis profiles (tests/test_fuzz_fmi.py scales its budgets from max_examples):
# "ci", the default, about a minute of FMI fuzzing, the same examples every run;
# "long" (--hypothesis-profile=long, scripts/fuzz.sh), random and long.
_FUZZ = dict(deadline=None, database=None, print_blob=True,
             suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile("ci", max_examples=1500, derandomize=True, **_FUZZ)
settings.register_profile("long", max_examples=int(os.environ.get("CONTARM_FUZZ_EXAMPLES",
                                                                  "20000")), **_FUZZ)
settings.load_profile("ci")


@pytest.fixture(scope="session")
def core():
    from contarm.model import core as core_module
    core_module.lib()  # fails clearly if the library has not been built
    return core_module


def random_states(n: int, seed: int = 1, p: ArmParams = ArmParams()) -> list[tuple[np.ndarray, np.ndarray]]:
    """(q, qdot) inside and beyond the limits, plus the special configurations
    of the core issue: exactly straight, near-straight (phi ~ 1e-9, 1e-5) and
    maximum bending (phi >= 3.2)."""
    rng = np.random.default_rng(seed)
    span = p.l_max - p.l_min
    states = []
    for i in range(n):
        kind = i % 6
        qdot = rng.normal(scale=0.3, size=3)
        if kind == 0:      # inside the limits
            q = rng.uniform(p.l_min, p.l_max, size=3)
        elif kind == 1:    # beyond them
            q = rng.uniform(p.l_min - 0.3 * span, p.l_max + 0.3 * span, size=3)
        elif kind == 2:    # exactly straight
            q = np.full(3, rng.uniform(p.l_min, p.l_max))
        elif kind == 3:    # near-straight, phi ~ 1e-9 or 1e-5
            phi = 1e-9 if i % 12 == 3 else 1e-5
            q = np.full(3, rng.uniform(p.l_min, p.l_max)) + _bend(p, phi, rng.uniform(-np.pi, np.pi))
        elif kind == 4:    # maximum bending: one actuator at l_max or beyond
            q = np.zeros(3)
            q[rng.integers(3)] = p.l_max * rng.uniform(1.0, 1.05)
        else:              # strongly bent, phi >= 3.2, any plane
            q = np.full(3, 0.015) + _bend(p, rng.uniform(3.2, 3.5), rng.uniform(-np.pi, np.pi))
        states.append((q, qdot))
    return states


@pytest.fixture(scope="session")
def dask_executor():
    """A real LocalCluster of 2 single-threaded worker processes, shared by
    tests/test_sweep.py and tests/test_fit.py (started once: about 3 s)."""
    from contarm import paths
    if not paths.have_fmus():
        pytest.skip("build the FMUs first: bash scripts/build.sh")
    from contarm.distributed.cluster import open_executor
    with open_executor(workers=2) as ex:
        yield ex


def rk4(f, q, qdot, h, steps, each):
    """Integrates qddot = f(q, qdot) with an elementwise RK4, calling each(q) after every step
    (scipy's solvers combine stages through BLAS, whose kernels may round
    the components differently and break a symmetry by an ulp on their own)."""
    for _ in range(steps):
        k1q, k1v = qdot, f(q, qdot)
        k2q, k2v = qdot + 0.5 * h * k1v, f(q + 0.5 * h * k1q, qdot + 0.5 * h * k1v)
        k3q, k3v = qdot + 0.5 * h * k2v, f(q + 0.5 * h * k2q, qdot + 0.5 * h * k2v)
        k4q, k4v = qdot + h * k3v, f(q + h * k3q, qdot + h * k3v)
        q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qdot = qdot + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        each(q)
    return q, qdot
