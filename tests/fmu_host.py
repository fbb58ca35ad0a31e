"""Helpers of the sanitizer tests of the FMUs (tests/test_fmu_asan.py, tests/test_pid_asan.py,
tests/test_signal_fmu.py and the hardening tests; no tests here).

- run_asan_host: builds a small C host (HOST_PREAMBLE + the test's main) with
  -fsanitize=address and runs it against the FMU's linux64 binary with
  LeakSanitizer on;
- run_pytest_under_asan: runs test files in a Python subprocess with libasan
  preloaded (leak checks off there: the interpreter itself does not free
  everything), so that they load the sanitizer build of an FMU.
The callers keep their assertions on the returned processes.
"""
from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Included by every host: the FMI types and LOAD(fmi2X), which declares the
# function pointer fmi2X from the dlopen()ed library `lib` (return 2 if missing).
HOST_PREAMBLE = r"""
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(lib, #name); \
    if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }
"""


def libasan() -> str:
    """gcc's libasan.so (resolved), for LD_PRELOAD."""
    out = subprocess.run(["gcc", "-print-file-name=libasan.so"], capture_output=True,
                         text=True, check=True).stdout.strip()
    return os.path.realpath(out)


def run_asan_host(fmu: Path, host_main: str, tmp_path: Path, *args: str,
                  timeout: float = 300) -> subprocess.CompletedProcess[str]:
    """Compiles HOST_PREAMBLE + host_main with AddressSanitizer and runs
    `host <FMU's .so> <guid> args...` (detect_leaks=1, halt_on_error=1, exit code 23
    on a leak)."""
    import fmpy
    from fmpy import read_model_description

    md = read_model_description(str(fmu))
    binary = f"binaries/linux64/{md.coSimulation.modelIdentifier}.so"
    with zipfile.ZipFile(fmu) as z:
        z.extract(binary, tmp_path)
    src = tmp_path / "host.c"
    src.write_text(HOST_PREAMBLE + host_main)
    exe = tmp_path / "host"
    fmi = Path(fmpy.__file__).parent / "c-code"
    subprocess.run(["gcc", "-std=c99", "-g", "-fsanitize=address", "-fno-omit-frame-pointer",
                    f"-I{fmi}", str(src), "-o", str(exe), "-ldl"], check=True)
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:halt_on_error=1",
               LSAN_OPTIONS="exitcode=23")
    return subprocess.run([str(exe), str(tmp_path / binary), md.guid, *args], env=env,
                          capture_output=True, text=True, timeout=timeout)


def run_pytest_under_asan(env: dict[str, str], *pytest_args: str,
                          timeout: float = 600) -> subprocess.CompletedProcess[str]:
    """`python -m pytest -q -p no:cacheprovider pytest_args...` in the repository with
    libasan preloaded and env added to the environment (which FMU to load)."""
    full_env = dict(os.environ, LD_PRELOAD=libasan(), CONTARM_NESTED_PYTEST="1",
                    ASAN_OPTIONS="detect_leaks=0:halt_on_error=1:verify_asan_link_order=0",
                    **env)
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           *pytest_args], cwd=ROOT, env=full_env, capture_output=True,
                          text=True, timeout=timeout)
