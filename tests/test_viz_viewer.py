"""The interactive viewer (docs/scenes.md, "Seeing the arm") in a real browser: headless
Chromium (Debian's ``chromium``, installed by scripts/setup.sh) loads the self-contained HTML
file offline, reports no script or console error, and the screenshots of its 3D view show the
arm: not blank, and different when the time slider is moved (``#t=...`` sets the slider through its
own input handler). One and three sections."""
from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

from contarm.viz.rundata import load_run
from contarm.viz.viewer import write_viewer
from viz_runs import scene_run

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
         "--window-size=1280,760", "--virtual-time-budget=8000", "--enable-logging=stderr",
         "--v=0"]


def chromium() -> str:
    exe = shutil.which("chromium")
    if exe is None:
        pytest.fail("chromium not found: scripts/setup.sh installs Debian's chromium")
    return exe


def browse(url: str, *args: str) -> subprocess.CompletedProcess[str]:
    with tempfile.TemporaryDirectory(prefix="contarm_chromium_") as profile:
        return subprocess.run([chromium(), *FLAGS, f"--user-data-dir={profile}", *args, url],
                              capture_output=True, text=True, timeout=180)


def screenshot(url: str, path: Path) -> np.ndarray:
    from PIL import Image

    r = browse(url, f"--screenshot={path}")
    assert path.exists(), r.stderr[-2000:]
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"), dtype=int)


@pytest.fixture(scope="module", params=["arm3_scurve", "fig5_air"])
def page(request, tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess[str]]:
    """The viewer of a short run, and Chromium's DOM of it opened at t = 0.5 s."""
    _, _, d = scene_run(request.param)
    run = load_run(d)
    html = write_viewer(run, tmp_path_factory.mktemp("view") / f"{run.scene}.html", fps=10)
    return html, browse(html.as_uri() + "#t=0.5", "--dump-dom")


def test_the_file_is_self_contained(page) -> None:
    html, _ = page
    text = html.read_text()
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=|<iframe|@import", text)
    assert "plotly.js v" in text[:200000]                      # the library is inside


def test_chromium_loads_it_without_errors(page) -> None:
    html, r = page
    dom = r.stdout
    assert 'data-status="ready"' in dom, (dom[-3000:], r.stderr[-3000:])
    errors = re.search(r'<pre id="errors">(.*?)</pre>', dom, re.S)
    assert errors is not None and errors.group(1).strip() == "", errors
    assert not re.search(r"CONSOLE.*(Uncaught|Error)", r.stderr), r.stderr[-3000:]
    assert 'data-frame="5"' in dom                           # 10 frames/s: t = 0.5 s


def test_the_3d_view_shows_the_arm_and_follows_the_slider(page, tmp_path) -> None:
    html, r = page
    dom = r.stdout
    left, top, width, height = map(int, re.search(r'data-arm-rect="([\d,]+)"', dom).group(1)
                                   .split(","))
    assert width > 300 and height > 300
    crop = (slice(top, top + height), slice(left, left + width))
    early = screenshot(html.as_uri() + "#t=0", tmp_path / "a.png")[crop]
    late = screenshot(html.as_uri() + "#t=9", tmp_path / "b.png")[crop]
    for im in (early, late):
        ink = (np.abs(im - 255).sum(axis=2) > 90).mean()      # not white
        assert ink > 0.01, ink
        colored = ((im.max(axis=2) - im.min(axis=2)) > 60).mean()   # the sections' colours
        assert colored > 0.001, colored
    changed = (np.abs(early - late).sum(axis=2) > 60).mean()
    assert changed > 0.003, changed
