"""The reference result of an FMU's default experiment, for its ``documentation/``: a CSV of
every Real output and an SVG plot of them, made by running the freshly built FMU (a post-build
step of the CMake build, cmake/fmu_reference.cmake).

The run: fmpy's FMU2Slave, ``fmi2SetupExperiment`` with the DefaultExperiment's start time and
tolerance, every input and parameter at its start value, fixed communication steps of the
DefaultExperiment's ``stepSize`` up to its ``stopTime`` (t_k = start + k*step), outputs read
after initialisation and then every ``ceil(n / MAX_ROWS)`` steps. The same FMU gives the same
files (the SVG carries no date), so a tool can check that it runs the FMU as we do.

    python -m contarm.cosim.fmu_reference FMU OUTDIR [--into-fmu]

writes OUTDIR/<model>_reference.csv and .svg; ``--into-fmu`` also adds them to the FMU as
``documentation/reference.csv`` and ``documentation/reference.svg``.
"""
from __future__ import annotations

import argparse
import math
import shutil
import tempfile
import zipfile
from pathlib import Path
from typing import Any, Sequence

import numpy as np

MAX_ROWS = 1000
DOC_NAMES = ("documentation/reference.csv", "documentation/reference.svg")


def run_default_experiment(fmu: Path) -> tuple[list[str], np.ndarray]:
    """(column names, rows) of the default experiment: "time" and every Real output."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu))
    de = md.defaultExperiment
    start = float(de.startTime or 0.0)
    stop, step = float(de.stopTime), float(de.stepSize)
    tol = float(de.tolerance) if de.tolerance is not None else None
    outs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    vrs = [v.valueReference for v in outs]
    n = int(round((stop - start) / step))
    every = max(1, math.ceil(n / MAX_ROWS))
    unzipdir = extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="reference")
    rows: list[list[float]] = []
    try:
        slave.instantiate()
        slave.setupExperiment(tolerance=tol, startTime=start)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        rows.append([start] + list(slave.getReal(vrs)))
        for k in range(n):
            slave.doStep(start + k * step, step)
            if (k + 1) % every == 0 or k + 1 == n:
                rows.append([start + (k + 1) * step] + list(slave.getReal(vrs)))
        slave.terminate()
        slave.freeInstance()
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    return ["time"] + [v.name for v in outs], np.array(rows)


def csv_text(names: Sequence[str], rows: np.ndarray) -> str:
    """Comma-separated, a header line, every value as the shortest decimal that reads back."""
    lines = [",".join(names)]
    lines += [",".join(repr(float(x)) for x in row) for row in rows]
    return "\n".join(lines) + "\n"


def _units(fmu: Path) -> dict[str, str]:
    from fmpy import read_model_description
    md = read_model_description(str(fmu))
    return {v.name: v.unit or (v.declaredType.unit if v.declaredType is not None else None) or ""
            for v in md.modelVariables}


def write_svg(fmu: Path, names: Sequence[str], rows: np.ndarray, path: Path) -> None:
    """One panel per array output (l[1..3]) and per unit of the scalar ones, in the display
    units (mm, deg) of modelDescription."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "contarm-reference"   # the same ids at every run
    units = _units(fmu)
    display = {"m": ("mm", 1e3), "rad": ("deg", 180.0 / math.pi)}
    groups: dict[tuple[str, str], list[int]] = {}
    for j, name in enumerate(names[1:], 1):
        unit = units.get(name, "")
        groups.setdefault((unit, name.split("[")[0] if "[" in name else ""), []).append(j)
    fig, axes = plt.subplots(len(groups), 1, figsize=(7, 1.8 * len(groups) + 0.6),
                             sharex=True, squeeze=False)
    for ax, ((unit, _), cols) in zip(axes[:, 0], groups.items()):
        shown, factor = display.get(unit, (unit, 1.0))
        for j in cols:
            ax.plot(rows[:, 0], rows[:, j] * factor, label=names[j])
        ax.set_ylabel(f"[{shown or '1'}]")
        ax.legend(fontsize="small", ncol=3, loc="best")
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"{fmu.stem}: default experiment, inputs and parameters at their start values")
    fig.tight_layout()
    fig.savefig(path, format="svg", metadata={"Date": None})
    plt.close(fig)


def add_to_fmu(fmu: Path, files: Sequence[Path]) -> None:
    """Adds (or replaces) documentation/reference.csv and .svg in the FMU archive."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / fmu.name
        with zipfile.ZipFile(fmu) as zin, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
            for item in zin.infolist():
                if item.filename not in DOC_NAMES:
                    zout.writestr(item, zin.read(item.filename))
            for src, name in zip(files, DOC_NAMES):
                info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
                info.compress_type = zipfile.ZIP_DEFLATED
                zout.writestr(info, src.read_bytes())
        shutil.move(str(out), str(fmu))


def make_reference(fmu: Path, outdir: Path) -> tuple[Path, Path]:
    outdir.mkdir(parents=True, exist_ok=True)
    names, rows = run_default_experiment(fmu)
    csv = outdir / f"{fmu.stem}_reference.csv"
    svg = outdir / f"{fmu.stem}_reference.svg"
    csv.write_text(csv_text(names, rows))
    write_svg(fmu, names, rows, svg)
    return csv, svg


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m contarm.cosim.fmu_reference",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("fmu", type=Path)
    ap.add_argument("outdir", type=Path)
    ap.add_argument("--into-fmu", action="store_true",
                    help="also add them to the FMU as documentation/reference.csv and .svg")
    args: Any = ap.parse_args(argv)
    files = make_reference(args.fmu, args.outdir)
    if args.into_fmu:
        add_to_fmu(args.fmu, files)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
