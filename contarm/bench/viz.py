"""Render times of the pictures: ``python -m contarm bench viz [--repeat 3]``.

Runs two 1 s scenes (fig5_air, one section; arm3_scurve to 1 s, three sections) into a
scratch directory, then times, per scene, the scene figure with its shape panel, the
animation at real time and 25 frames/s (drawing the frames once, then the MP4 and the GIF)
and the viewer's HTML file: wall-clock and CPU seconds of this process (ffmpeg is a child
process: its CPU is in the wall time only). The best of ``--repeat`` runs each. Writes
docs/results/viz.md.
"""
from __future__ import annotations

import dataclasses
import os
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from .. import paths
from ..analysis.results import command_line, command_parser, write_results

SCENES = ("fig5_air", "arm3_scurve")
STOP = 1.0


def _best(fn: Callable[[], Any], repeat: int) -> tuple[float, float, Any]:
    """(wall, CPU, result) of the run with the least wall-clock time."""
    best: tuple[float, float, Any] = (float("inf"), float("inf"), None)
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        run = (time.perf_counter() - w0, time.process_time() - c0, out)
        best = min(best, run, key=lambda r: r[0])
    return best


def measure(scratch: Path, repeat: int) -> list[dict[str, Any]]:
    from ..analysis.plots import plot_scene
    from ..cosim.master import run_scene
    from ..cosim.scene import load_scene
    from ..viz.animate import animate
    from ..viz.record import with_shape_record, write_arm_json
    from ..viz.rundata import load_run
    from ..viz.viewer import write_viewer

    rows = []
    for name in SCENES:
        scene = dataclasses.replace(with_shape_record(load_scene(paths.scene_file(name))),
                                    stop_time=STOP)
        result = run_scene(scene)
        d = scratch / name
        result.write_csv(d / f"{name}.csv")
        write_arm_json(scene, d)
        run = load_run(d)
        fig = _best(lambda: plot_scene(scene, result, d / f"{name}.png"), repeat)
        anim = _best(lambda: animate(run, d / name, 1.0, 25.0), repeat)
        view = _best(lambda: write_viewer(run, d / f"{name}.html"), repeat)
        res = anim[2]
        rows.append({"scene": name, "n": run.n_sections, "frames": res["frames"],
                     "figure": fig[:2], "animation": anim[:2], "draw": res["render_s"],
                     "encode": res["encode_s"], "viewer": view[:2],
                     "mp4_kB": res["files"]["mp4"].stat().st_size / 1e3,
                     "gif_kB": res["files"]["gif"].stat().st_size / 1e3,
                     "html_MB": (d / f"{name}.html").stat().st_size / 1e6})
    return rows


def table(rows: list[dict[str, Any]]) -> str:
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    lines = ["Each scene run to 1 s; animation at real time, 25 frames/s, MP4 and GIF from the "
             "same frames. Seconds, the repeat of least wall-clock time: wall clock (CPU of "
             f"this process). Load average during the measurement: {load} (1, 5, 15 min).", "",
             "| scene | sections | figure with shape panel | animation: frames | drawn | encoded "
             "| animation total | viewer HTML | MP4 | GIF | HTML |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| `{r['scene']}` | {r['n']} | {r['figure'][0]:.2f} ({r['figure'][1]:.2f}) | "
            f"{r['frames']} | {r['draw']:.2f} | {r['encode']:.2f} | {r['animation'][0]:.2f} "
            f"({r['animation'][1]:.2f}) | {r['viewer'][0]:.2f} ({r['viewer'][1]:.2f}) | "
            f"{r['mp4_kB']:.0f} kB | {r['gif_kB']:.0f} kB | {r['html_MB']:.1f} MB |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    ap = command_parser("bench viz", __doc__ or "", measures=True)
    ap.add_argument("--repeat", type=int, default=3, help="runs of each timing (best kept)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="contarm_bench_viz_") as tmp:
        text = table(measure(Path(tmp), max(1, args.repeat)))
    print(text)
    path = write_results("viz", "Render times of the arm's pictures", text,
                         command_line("bench viz", argv), args.results)
    print(f"written: {path}")
    return 0
