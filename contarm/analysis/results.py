"""Measured tables for the documentation: ``docs/results/<name>.md``.

Every command that measures a table (``bench core``, ``bench fmu``, ``report``, ``run-all``,
``report --only msf``) writes it through ``write_results``, so that each file says when,
on which machine and from which commit its numbers come:

    # <title>

    Measured 2025-01-31 14:02 UTC on Intel(R) Xeon(R) ... (2 cores), Linux 6.8 x86_64;
    commit 1a2b3c4+dirty; `python -m contarm bench core`.

    <body: the tables>

The directory is ``paths.results_dir()`` (``$CONTARM_RESULTS_DIR``, else docs/results/ of
the checkout); the tests point it at a temporary directory.
"""
from __future__ import annotations

import argparse
import datetime
import os
import platform
import shlex
import subprocess
from pathlib import Path
from typing import Sequence

from .. import paths
from ..atomic import write_text_atomic


def cpu_model(cpuinfo: Path = Path("/proc/cpuinfo")) -> str:
    """The CPU's model name ("model name" in /proc/cpuinfo), else platform.processor()."""
    try:
        for line in cpuinfo.read_text().splitlines():
            key, sep, value = line.partition(":")
            if sep and key.strip() in ("model name", "Model", "cpu model"):
                return " ".join(value.split())
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown CPU"


def machine() -> str:
    """'<CPU model> (<n> cores), <OS> <release> <arch>'."""
    u = platform.uname()
    return f"{cpu_model()} ({os.cpu_count() or '?'} cores), {u.system} {u.release} {u.machine}"


def git_commit(root: Path | None = None) -> str:
    """Short hash of HEAD, '+dirty' when tracked files differ from it (docs/results/ itself
    excluded: writing a table must not mark the next one dirty); 'unknown' outside a
    checkout or without git."""
    root = root if root is not None else paths.checkout_root()
    if root is None:
        return "unknown"

    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(root), *args], capture_output=True,
                              text=True, check=True, timeout=30).stdout.strip()

    try:
        head = git("rev-parse", "--short", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no", "--", ".",
                    ":(exclude)docs/results")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head + ("+dirty" if dirty else "")


def command_parser(verb: str, description: str, measures: bool = False
                   ) -> argparse.ArgumentParser:
    """The option parser of ``python -m contarm <verb>``; a command that ``measures`` a table
    also gets ``--results DIR`` (where write_results puts it)."""
    ap = argparse.ArgumentParser(prog=f"python -m contarm {verb}", description=description,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    if measures:
        ap.add_argument("--results", default=None, help="directory of the measured tables "
                        "(default: docs/results/, or $CONTARM_RESULTS_DIR)")
    return ap


def command_line(verb: str, argv: Sequence[str] | None) -> str:
    """'python -m contarm <verb> <arguments>': the command that measured a table."""
    return shlex.join(["python", "-m", "contarm", *verb.split(), *(argv or [])])


def header(command: str, when: datetime.datetime | None = None) -> str:
    """The provenance line: date, machine, commit and the command that measured."""
    when = when or datetime.datetime.now(datetime.timezone.utc)
    return (f"Measured {when:%Y-%m-%d %H:%M} UTC on {machine()}; commit {git_commit()}; "
            f"`{command}`.")


def write_results(name: str, title: str, body: str, command: str,
                  results_dir: str | Path | None = None) -> Path:
    """Write ``<results_dir>/<name>.md``: a title, the provenance line, then ``body``
    (Markdown tables). Returns the path."""
    path = paths.results_dir(results_dir) / f"{name}.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, f"# {title}\n\n{header(command)}\n\n{body.strip()}\n")
    return path
