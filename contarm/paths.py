"""Where things are: the one module that knows the layout of a checkout and of its build.

Every path the package needs comes from here; nothing else computes one from ``__file__``.
Each function takes an explicit argument first, then an environment variable, then the
default of a source checkout (the directory above this package when it holds
``pyproject.toml`` and ``fmu_src/``):

==================  ======================  ==========================================
what                environment variable    default in a checkout
==================  ======================  ==========================================
build directory     ``CONTARM_BUILD_DIR``   ``build/``
core library        ``CONTARM_CORE_LIB``    ``<build>/lib/libarm_core.so``
scene files         ``CONTARM_SCENARIOS``   ``scenarios/``
output directory    ``CONTARM_OUT_DIR``     ``out/`` (outside a checkout: ``./out``)
measured tables     ``CONTARM_RESULTS_DIR`` ``docs/results/``
their figures       ``CONTARM_FIGURES_DIR`` ``docs/figures/``
==================  ======================  ==========================================

The FMUs (``ContinuumArm.fmu``, ``JointPID.fmu``, ``Signal.fmu``) and the benchmark programs
live in the build directory. A product that is missing raises ``MissingFileError``, whose
message names the file and says how to build it; installed outside a checkout
(``pip install .``) with no ``CONTARM_BUILD_DIR``, the same error says how to point the package
at a build.
"""
from __future__ import annotations

import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
BUILD_HINT = "build it in a checkout with `bash scripts/build.sh`"
ARM_FMU_NAME = "ContinuumArm.fmu"
ARM3_FMU_NAME = "ContinuumArm3.fmu"
PID_FMU_NAME = "JointPID.fmu"
SIGNAL_FMU_NAME = "Signal.fmu"


class MissingFileError(FileNotFoundError):
    """A file the package needs is not there; the message names it and how to get it."""


def checkout_root() -> Path | None:
    """The source checkout this package runs from, or None (an installed copy)."""
    root = PACKAGE_DIR.parent
    if (root / "pyproject.toml").is_file() and (root / "fmu_src").is_dir():
        return root
    return None


def _env_path(name: str) -> Path | None:
    value = os.environ.get(name)
    return Path(value).expanduser().resolve() if value else None


def _in_checkout(relative: str, what: str, env: str) -> Path:
    root = checkout_root()
    if root is None:
        raise MissingFileError(
            f"{what}: contarm is installed outside a source checkout ({PACKAGE_DIR}) and "
            f"${env} is not set; set {env} (or pass the path explicitly)")
    return root / relative


def build_dir(explicit: str | Path | None = None) -> Path:
    """The build directory (``bash scripts/build.sh`` fills it)."""
    if explicit is not None:
        return Path(explicit).resolve()
    return _env_path("CONTARM_BUILD_DIR") or _in_checkout(
        "build", "the build directory (built FMUs, core library)", "CONTARM_BUILD_DIR")


def require(path: Path, what: str) -> Path:
    """``path`` if it is a file, else a MissingFileError naming it and how to build it."""
    if not path.is_file():
        raise MissingFileError(f"{path} not found ({what}): {BUILD_HINT}, or set "
                               "CONTARM_BUILD_DIR to a build directory that holds it")
    return path


def arm_fmu(build: str | Path | None = None, check: bool = True) -> Path:
    """build/ContinuumArm.fmu; ``check`` raises MissingFileError when it is not built."""
    path = build_dir(build) / ARM_FMU_NAME
    return require(path, "the ContinuumArm FMU") if check else path


def arm3_fmu(build: str | Path | None = None, check: bool = True) -> Path:
    """build/ContinuumArm3.fmu (three sections); ``check`` raises MissingFileError when it is
    not built."""
    path = build_dir(build) / ARM3_FMU_NAME
    return require(path, "the ContinuumArm3 FMU") if check else path


def pid_fmu(build: str | Path | None = None, check: bool = True) -> Path:
    """build/JointPID.fmu; ``check`` raises MissingFileError when it is not built."""
    path = build_dir(build) / PID_FMU_NAME
    return require(path, "the JointPID FMU") if check else path


def signal_fmu(build: str | Path | None = None, check: bool = True) -> Path:
    """build/Signal.fmu (the reference-signal source of SSP packages); ``check`` raises
    MissingFileError when it is not built."""
    path = build_dir(build) / SIGNAL_FMU_NAME
    return require(path, "the Signal FMU") if check else path


def have_fmus(build: str | Path | None = None) -> bool:
    """The arm and PID FMUs that the scenes need are built (False also when no build directory
    can be found)."""
    try:
        return arm_fmu(build, check=False).is_file() and pid_fmu(build, check=False).is_file()
    except MissingFileError:
        return False


def core_lib(explicit: str | Path | None = None, check: bool = True) -> Path:
    """The C core as a shared library (for the ctypes binding): build/lib/libarm_core.so."""
    if explicit is not None:
        path = Path(explicit)
    else:
        path = _env_path("CONTARM_CORE_LIB") or build_dir() / "lib" / "libarm_core.so"
    return require(path, "the C dynamics core library") if check else path


def bench_binary(name: str, check: bool = True) -> Path:
    """A benchmark program of the build: build/bin/<name>."""
    path = build_dir() / "bin" / name
    return require(path, f"the benchmark program {name}") if check else path


def scenarios_dir(explicit: str | Path | None = None) -> Path:
    """The directory of the paper's scene files (scenarios/)."""
    if explicit is not None:
        return Path(explicit)
    return _env_path("CONTARM_SCENARIOS") or _in_checkout(
        "scenarios", "the scene files", "CONTARM_SCENARIOS")


def scene_file(name: str) -> Path:
    """scenarios/<name>.toml."""
    return scenarios_dir() / f"{name}.toml"


def _writable(explicit: str | Path | None, env: str, relative: str) -> Path:
    """explicit, else $env, else <checkout>/relative (outside a checkout: ./relative)."""
    if explicit is not None:
        return Path(explicit)
    root = checkout_root()
    return _env_path(env) or (root if root is not None else Path.cwd()) / relative


def out_dir(explicit: str | Path | None = None) -> Path:
    """Where runs write their CSV, PNG and JSON files: out/ (./out outside a checkout)."""
    return _writable(explicit, "CONTARM_OUT_DIR", "out")


def report_dir(explicit: str | Path | None = None) -> Path:
    """out/report/: the accuracy and stability report's files."""
    return Path(explicit) if explicit is not None else out_dir() / "report"


def results_dir(explicit: str | Path | None = None) -> Path:
    """docs/results/: the measured tables that the documentation shows."""
    return _writable(explicit, "CONTARM_RESULTS_DIR", "docs/results")


def figures_dir(explicit: str | Path | None = None) -> Path:
    """docs/figures/: the figures that the documentation shows."""
    return _writable(explicit, "CONTARM_FIGURES_DIR", "docs/figures")
