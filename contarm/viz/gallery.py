"""The gallery: ``python -m contarm gallery [--out out/] [--update-docs]``.

For every scene of scenarios/ (or those named), the run in ``OUT/<scene>/`` (run now, without
its figure, where it is missing) gives one picture of the arm's shape at six instants
(``OUT/gallery/<scene>.png``), and the three-section S-curve an animated GIF
(``OUT/gallery/arm3_scurve.gif``). With ``--update-docs`` they are copied into
docs/figures/gallery/ and docs/gallery.md is written (the README links it and shows the GIF).
``run`` and ``run-all`` never write there.
"""
from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path
from typing import Sequence


from .. import paths
from .record import with_shape_record, write_arm_json
from .rundata import Run, RunDataError, load_run
from .snapshots import N_SNAPSHOTS, draw_snapshots, snapshot_indices
from .shape import arm_shape, bending_plane

GIF_SCENE = "arm3_scurve"
GIF_SPEED = 2.0        # the S-curve's 4 s in a 2 s loop
GIF_FPS = 20.0


def picture(run: Run, path: Path) -> Path:
    """The arm at N_SNAPSHOTS instants, fading early to late, its tip's path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    idx = snapshot_indices(run.time, run.lengths(), N_SNAPSHOTS)
    tip = (run.lengths(run.p_tip_names) if run.p_tip_names and
           all(n in run.columns for n in run.p_tip_names) else None)
    coarse = arm_shape(run.sections, run.lengths()[::max(1, len(run.time) // 400)], 5)
    u = bending_plane(coarse.backbone)
    if tip is not None and bending_plane(tip) is None:
        u = None
    fig = plt.figure(figsize=(5.2, 5.0))
    ax = fig.add_subplot(111, **({} if u is not None else {"projection": "3d"}))
    draw_snapshots(ax, run.sections, run.time[idx], run.lengths()[idx], tip, u)
    ax.set_title(run.title or run.scene, fontsize=9, wrap=True)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def ensure_run(scene_file: Path, out: Path, quiet: bool) -> Run:
    """The run of a scene in out/<scene>/, run now if missing (its CSV and arm.json, as
    ``python -m contarm run --no-plot`` writes them)."""
    from ..cosim.master import print_progress, run_scene
    from ..cosim.scene import load_scene

    scene = with_shape_record(load_scene(scene_file))
    try:
        return load_run(out / scene.name)
    except RunDataError:
        if not quiet:
            print(f"[{scene.name}] running (no run in {out})", file=sys.stderr)
        result = run_scene(scene, progress=None if quiet else print_progress(scene.name))
        result.write_csv(out / scene.name / f"{scene.name}.csv")
        write_arm_json(scene, out / scene.name)
        return load_run(out / scene.name)


def markdown(entries: list[tuple[str, str, str]]) -> str:
    lines = ["# Gallery", "",
             "One picture per scene of `scenarios/`: the arm at six instants from the start "
             "(light) to the end (dark) of its run, evenly spaced along its motion, drawn from the recorded actuator "
             "lengths with the C core's kinematics (`contarm/viz/`), with the tip's path "
             "dotted; in the bending plane where the motion stays in one vertical plane, "
             "else in 3D. Made by `python -m contarm gallery --update-docs` (it runs the "
             "scenes that `out/` lacks). To animate or explore any run: "
             "[scenes.md](scenes.md#seeing-the-arm-shape-panels-animations-the-3d-viewer).", "",
             f"![The three-section S-curve](figures/gallery/{GIF_SCENE}.gif)", ""]
    for name, title, png in entries:
        lines += [f"## {name}", "", title, "", f"![{name}](figures/gallery/{png})", ""]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m contarm gallery", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*", type=Path, help="scene files (default: scenarios/)")
    ap.add_argument("--out", type=Path, default=None, help="output directory (out/)")
    ap.add_argument("--update-docs", action="store_true",
                    help="copy into docs/figures/gallery/ and write docs/gallery.md")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    out = paths.out_dir(args.out)
    files = args.scenes or sorted(paths.scenarios_dir().glob("*.toml"))
    made: list[tuple[str, str, Path]] = []
    gif: Path | None = None
    for f in files:
        try:
            run = ensure_run(f, out, args.quiet)
        except RunDataError as exc:
            print(f"skipped {f}: {exc}", file=sys.stderr)
            continue
        png = picture(run, out / "gallery" / f"{run.scene}.png")
        made.append((run.scene, run.title, png))
        print(f"written: {png}")
        if run.scene == GIF_SCENE:
            from .animate import animate

            res = animate(run, out / "gallery" / GIF_SCENE, GIF_SPEED, GIF_FPS, ("gif",),
                          size=(4.8, 4.4), dpi=100)
            gif = res["files"]["gif"]
            print(f"written: {gif} ({res['frames']} frames)")
    if args.update_docs:
        root = paths.checkout_root()
        if root is None:
            print("error: --update-docs needs a checkout", file=sys.stderr)
            return 2
        dest = root / "docs" / "figures" / "gallery"
        dest.mkdir(parents=True, exist_ok=True)
        for _, _, png in made:
            shutil.copy(png, dest / png.name)
        if gif is not None:
            shutil.copy(gif, dest / gif.name)
        (root / "docs" / "gallery.md").write_text(
            markdown([(n, t, p.name) for n, t, p in made]) + "\n")
        print(f"updated: {dest} and docs/gallery.md")
    return 0 if made else 2


