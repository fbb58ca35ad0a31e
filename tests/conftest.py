"""Shared fixtures (the C core's binding, the build directory, a Dask cluster) and the suite's
rules (skips on CI, Hypothesis profiles). Helpers that tests import are in tests/support/."""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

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


@pytest.fixture(scope="session")
def build_dir() -> Path:
    """The build directory (build/, or $CONTARM_BUILD_DIR): tests/support/build.py's BUILD."""
    from support import build   # here, not at the top: tests/test_fresh_machine.py copies
    return build.BUILD          # this file alone to run the CI rule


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
