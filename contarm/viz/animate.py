"""Animations of a run: ``python -m contarm animate OUT_DIR [--speed S] [--fps F]``.

Writes ``OUT_DIR/<scene>.mp4`` (H.264 through ffmpeg) and ``OUT_DIR/<scene>.gif`` (Pillow):
the arm (backbone per section, actuator lines, plates) at every frame, a time stamp, the
tip's trail and, where the scene has them, the shape the joint references command (dashed)
and the tip target. Frame k shows the recorded sample nearest to ``t0 + k * speed / fps``:
``speed`` 1 is real time. Each frame is drawn once (matplotlib, Agg) and goes to both files.
"""
from __future__ import annotations

import argparse
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from numpy.typing import NDArray

from .rundata import Run, RunDataError, load_run
from .shape import ArmShape, arm_shape, bending_plane

FloatArray = NDArray[np.float64]
SECTION_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
                  "#e377c2", "#17becf")


@dataclass(frozen=True)
class Frames:
    """What every frame shows: recorded sample indices and their times, the shapes."""
    index: NDArray[np.intp]
    time: FloatArray
    shape: ArmShape
    reference: ArmShape | None
    tip: FloatArray                  # (T, 3) tip at every recorded sample (the trail)
    target: FloatArray | None        # (T, 3) tip target, where recorded


def frame_times(t0: float, t1: float, speed: float, fps: float) -> FloatArray:
    if speed <= 0 or fps <= 0:
        raise ValueError(f"speed {speed} and fps {fps} must be > 0")
    n = int(np.floor((t1 - t0) * fps / speed + 1e-9)) + 1
    return t0 + np.arange(n) * speed / fps


def frames_of(run: Run, speed: float = 1.0, fps: float = 25.0, n_points: int = 15) -> Frames:
    times = frame_times(float(run.time[0]), float(run.time[-1]), speed, fps)
    idx = run.indices_at(times)
    tip = arm_shape(run.sections, run.lengths(), 2).tip if not run.p_tip_names or \
        any(n not in run.columns for n in run.p_tip_names) else run.lengths(run.p_tip_names)
    return Frames(idx, run.time[idx], run.shape_at(idx, n_points),
                  run.reference_shape_at(idx, n_points), tip, run.tip_target())


class Scene2D3D:
    """The artists of one frame, updated in place (2D in the bending plane, else 3D)."""

    def __init__(self, run: Run, fr: Frames, size: tuple[float, float], dpi: int) -> None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        pts = [fr.shape.backbone, fr.tip]
        if fr.reference is not None:
            pts.append(fr.reference.backbone)
        self.u = bending_plane(np.concatenate([p.reshape(-1, 3) for p in pts]))
        self.fig = plt.figure(figsize=size, dpi=dpi)
        three = self.u is None
        self.ax: Any = self.fig.add_subplot(111, **({"projection": "3d"} if three else {}))
        self.fr, self.n = fr, fr.shape.n_sections
        lo, hi = fr.shape.bounds()
        for extra in (fr.tip, None if fr.reference is None else fr.reference.backbone,
                      fr.target):
            if extra is not None:
                e = extra.reshape(-1, 3)
                lo, hi = np.minimum(lo, e.min(axis=0)), np.maximum(hi, e.max(axis=0))
        self._limits(lo, hi)
        ax = self.ax
        self.ref_lines = [] if fr.reference is None else \
            [self._line("0.45", 1.4, "--", label="reference" if j == 0 else None)
             for j in range(self.n)]
        self.target = None if fr.target is None else \
            self._line("k", 0, "", marker="x", ms=9, label="tip target")
        self.trail = self._line("0.3", 0.9, ":", label="tip trail")
        self.backbone = [self._line(SECTION_COLORS[j % 8], 2.6, "-", label=f"section {j + 1}")
                         for j in range(self.n)]
        self.actuators = [[self._line(SECTION_COLORS[j % 8], 0.8, "-", alpha=0.6)
                           for _ in range(3)] for j in range(self.n)]
        self.rims = [self._line("k", 1.2, "-") for _ in range(self.n + 1)]
        self.stamp = self.fig.text(0.02, 0.965, "", fontsize=11, family="monospace",
                                   va="top")
        ax.set_title(run.title or run.scene, fontsize=9, loc="right")
        ax.legend(fontsize=7, loc="lower right" if not three else "upper right")
        self.fig.tight_layout()

    def _limits(self, lo: FloatArray, hi: FloatArray) -> None:
        ax = self.ax
        if self.u is None:
            c, h = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-3) * 1.05
            ax.set_xlim(c[0] - h, c[0] + h)
            ax.set_ylim(c[1] - h, c[1] + h)
            ax.set_zlim(c[2] - h, c[2] + h)
            ax.set_box_aspect((1, 1, 1))
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
            ax.set_zlabel("z [m]")
        else:
            box = np.array([[lo[0], lo[1], lo[2]], [hi[0], hi[1], hi[2]],
                            [lo[0], hi[1], lo[2]], [hi[0], lo[1], hi[2]]])
            b = self._p(box)
            (x0, z0), (x1, z1) = b.min(axis=0), b.max(axis=0)
            m = 0.05 * max(x1 - x0, z1 - z0)
            x0, x1, z0, z1 = x0 - m, x1 + m, z0 - m, z1 + m
            w, h = self.fig.get_size_inches()
            want = 0.9 * w / h                  # widen the narrow side: the arm fills the frame
            if (x1 - x0) < want * (z1 - z0):
                c, half = (x0 + x1) / 2, want * (z1 - z0) / 2
                x0, x1 = c - half, c + half
            elif (z1 - z0) * want < (x1 - x0):
                c, half = (z0 + z1) / 2, (x1 - x0) / want / 2
                z0, z1 = c - half, c + half
            ax.set_xlim(x0, x1)
            ax.set_ylim(z0, z1)
            ax.set_aspect("equal", adjustable="box")
            ax.grid(True, alpha=0.3)
            ax.set_xlabel("x [m]" if abs(self.u[0]) > 1 - 1e-9 else "horizontal [m]")
            ax.set_ylabel("z [m]")

    def _p(self, pts: FloatArray) -> FloatArray:
        if self.u is None:
            return pts
        return np.stack([pts[..., :3] @ self.u, pts[..., 2]], axis=-1)

    def _line(self, color: Any, lw: float, ls: str, **kw: Any) -> Any:
        empty: list[list[float]] = [[], [], []] if self.u is None else [[], []]
        return self.ax.plot(*empty, color=color, lw=lw, ls=ls, **kw)[0]

    @staticmethod
    def _set(line: Any, pts: FloatArray) -> None:
        if pts.shape[-1] == 3:
            line.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
        else:
            line.set_data(pts[:, 0], pts[:, 1])

    def draw(self, k: int) -> NDArray[np.uint8]:
        """Frame k as an RGB image."""
        fr, s = self.fr, self.fr.shape
        for j in range(self.n):
            self._set(self.backbone[j], self._p(s.backbone[k, j]))
            for i in range(3):
                self._set(self.actuators[j][i], self._p(s.actuators[k, j, i]))
            if fr.reference is not None:
                self._set(self.ref_lines[j], self._p(fr.reference.backbone[k, j]))
        for m in range(self.n + 1):
            self._set(self.rims[m], self._p(s.plate_rims[k, m]))
        upto = int(fr.index[k]) + 1
        self._set(self.trail, self._p(fr.tip[:upto]))
        if self.target is not None and fr.target is not None:
            self._set(self.target, self._p(fr.target[upto - 1:upto]))
        self.stamp.set_text(f"t = {fr.time[k]:6.3f} s")
        self.fig.canvas.draw()
        return np.asarray(self.fig.canvas.buffer_rgba())[..., :3].copy()  # type: ignore


def ffmpeg() -> str:
    exe = shutil.which("ffmpeg")
    if exe is None:
        raise RunDataError("ffmpeg not found (Debian: apt-get install ffmpeg; "
                           "scripts/setup.sh installs it)")
    return exe


def write_mp4(images: Sequence[NDArray[np.uint8]], fps: float, path: Path) -> Path:
    h, w = images[0].shape[:2]
    cmd = [ffmpeg(), "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
           "-s", f"{w}x{h}", "-r", f"{fps:g}", "-i", "-", "-vf",
           "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
           "-preset", "veryfast", "-movflags", "+faststart", str(path)]
    data = b"".join(np.ascontiguousarray(im).tobytes() for im in images)
    subprocess.run(cmd, input=data, check=True, timeout=600)
    return path


def write_gif(images: Sequence[NDArray[np.uint8]], fps: float, path: Path) -> Path:
    from PIL import Image

    frames = [Image.fromarray(im).quantize(colors=128, method=Image.Quantize.FASTOCTREE)
              for im in images]
    frames[0].save(path, save_all=True, append_images=frames[1:], loop=0,
                   duration=max(20, int(round(1000 / fps))), optimize=True)
    return path


def animate(run: Run, stem: Path, speed: float = 1.0, fps: float = 25.0,
            formats: Sequence[str] = ("mp4", "gif"), size: tuple[float, float] = (5.6, 5.0),
            dpi: int = 80) -> dict[str, Any]:
    """Render the frames once, write ``stem.mp4`` / ``stem.gif``; returns the paths and
    the seconds spent rendering and encoding."""
    import matplotlib.pyplot as plt

    t_start = time.perf_counter()
    fr = frames_of(run, speed, fps)
    art = Scene2D3D(run, fr, size, dpi)
    images = [art.draw(k) for k in range(len(fr.index))]
    plt.close(art.fig)
    t_drawn = time.perf_counter()
    stem.parent.mkdir(parents=True, exist_ok=True)
    files = {}
    for f in formats:
        writer = {"mp4": write_mp4, "gif": write_gif}[f]
        files[f] = writer(images, fps, stem.with_suffix("." + f))
    return {"files": files, "frames": len(images), "render_s": t_drawn - t_start,
            "encode_s": time.perf_counter() - t_drawn}


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m contarm animate", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", type=Path, help="a run's directory (out/<scene>/)")
    ap.add_argument("--speed", type=float, default=1.0,
                    help="simulated seconds per second of video (1: real time)")
    ap.add_argument("--fps", type=float, default=25.0, help="frames per second (25)")
    ap.add_argument("--format", choices=("mp4", "gif"), action="append", default=None,
                    help="only this format (repeatable; default: both)")
    ap.add_argument("--out", type=Path, default=None,
                    help="file stem (default: OUT_DIR/<scene>)")
    args = ap.parse_args(argv)
    try:
        run = load_run(args.run)
        res = animate(run, args.out or args.run / run.scene, args.speed, args.fps,
                      args.format or ("mp4", "gif"))
    except (RunDataError, ValueError) as exc:
        print(f"error: {exc}", file=__import__("sys").stderr)
        return 2
    for path in res["files"].values():
        print(f"written: {path}")
    print(f"{res['frames']} frames: drawn in {res['render_s']:.2f} s, encoded in "
          f"{res['encode_s']:.2f} s")
    return 0
