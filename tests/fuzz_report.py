"""Writes the summary of a long fuzzing run (scripts/fuzz.sh) as Markdown to stdout:

    python3 tests/fuzz_report.py <stats.json> <pytest.log> <pytest exit code> <seconds>

stats.json is what tests/test_fuzz_fmi.py writes when CONTARM_FUZZ_STATS names it.
"""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

from fuzz_model import DEFECTS, OPEN

ROOT = Path(__file__).resolve().parents[1]
COLUMNS = ("OK", "Warning", "Discard", "Error", "instance", "null", "-")


def git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout.strip()


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{platform.node()}, {cpu}, {os.cpu_count()} cores, {platform.platform()}"


def render(stats: dict, log: str, rc: int, seconds: int, when: float) -> str:
    changed = git("status", "--porcelain", "--untracked-files=no", "--", ".",
                  ":!docs/results/fuzz.md")
    dirty = " (with uncommitted changes)" if changed else ""
    summary = log.strip().splitlines()[-1].strip("= ") if log.strip() else "(no output)"
    out = [
        "# FMI fuzzing: long run",
        "",
        "Written by `scripts/fuzz.sh` (tests/test_fuzz_fmi.py with the Hypothesis profile",
        "`long`: random call sequences over every fmi2 function of both FMUs, corrupted",
        "FMU states, random parameters, each sequence in a worker process; invariants in",
        "tests/fuzz_model.py).",
        "",
        f"- date: {time.strftime('%Y-%m-%d %H:%M %Z', time.localtime(when))}",
        f"- machine: {machine()}",
        f"- commit: {git('rev-parse', '--short', 'HEAD')} ({git('log', '-1', '--format=%s')[:70]}){dirty}",
        f"- budget: {stats['examples']} examples per fuzz test before scaling; wall time {seconds} s",
        f"- pytest: exit code {rc}, `{summary.strip()}`",
        "",
        "| FMU | sequences | calls | crashes | hangs | worker restarts | seconds in calls |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    fmus = stats["fmus"]
    for name, s in fmus.items():
        out.append(f"| {name} | {s['sequences']} | {s['calls']} | {s['crashes']} | {s['hangs']} "
                   f"| {s['restarts']} | {s['seconds']} |")
    out += ["", "## Failures", ""]
    out += [f"- `{f}`" for f in stats["failures"]] or ["none"]
    out += ["", "## Known defects met", "",
            "Violations of the invariants that are instances of a defect still open",
            "(`fuzz_model.OPEN`), tolerated and counted; D6 is tolerated by modelling it (the",
            "state is kept after an illegal call), so it is not counted.", ""]
    for name, s in fmus.items():
        met = ", ".join(f"{d} x{n}" for d, n in sorted(s["tolerated"].items())) or "none"
        out.append(f"- {name}: {met}")
    out += [""] + [f"- {d} ({'open' if d in OPEN else 'fixed'}): {text}"
                   for d, text in DEFECTS.items()]
    for name, s in fmus.items():
        out += ["", f"## Statuses seen: {name}", "",
                "| function | " + " | ".join(COLUMNS) + " |",
                "|---|" + "---:|" * len(COLUMNS)]
        for fn, counts in s["statuses"].items():
            out.append(f"| {fn} | " + " | ".join(str(counts.get(c, "")) for c in COLUMNS) + " |")
    return "\n".join(out) + "\n"


def main() -> int:
    stats_path, log_path, rc, seconds = sys.argv[1:5]
    stats = json.loads(Path(stats_path).read_text())
    log = Path(log_path).read_text() if Path(log_path).is_file() else ""
    when = Path(stats_path).stat().st_mtime      # the end of the run
    sys.stdout.write(render(stats, log, int(rc), int(seconds), when))
    return 0


if __name__ == "__main__":
    sys.exit(main())
