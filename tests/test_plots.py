"""Figures for print: PNG at 200 dpi and SVG beside it, coinciding curves told apart, a
quantity zero to round-off on an axis that shows it is zero, units on every axis."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from contarm.analysis import plots


def test_every_figure_is_png_at_200_dpi_and_svg(tmp_path: Path) -> None:
    from PIL import Image
    fig, ax = plots.plt.subplots()
    ax.plot([0, 1], [0, 1])
    png = plots.save_figure(fig, tmp_path / "f.png")
    with Image.open(png) as im:
        assert tuple(round(v) for v in im.info["dpi"]) == (200, 200)
    assert (tmp_path / "f.svg").read_text().lstrip().startswith("<?xml")


def test_coinciding_curves_are_grouped() -> None:
    t = np.linspace(0, 1, 101)
    l1, l2 = np.sin(t), 0.1 * np.cos(t)
    l3 = l2 + 1e-12                                    # equal to round-off
    assert plots.coinciding_groups([l1, l2, l3]) == [[0], [1, 2]]
    assert plots.coinciding_groups([l1, l2, l2 + 1e-3]) == [[0], [1], [2]]
    assert plots._join_labels(["$l_{2}$", "$l_{3}$"]) == "$l_{2} = l_{3}$"


def test_round_off_is_recognised() -> None:
    assert plots.is_round_off([np.full(10, 7e-15), np.zeros(3)])
    assert not plots.is_round_off([np.full(10, 1e-6)])


def test_axis_labels_carry_units() -> None:
    assert plots.axis_label("arm.l[1]") == "$l_{1}$ [m]"
    assert plots.axis_label("arm.phi") == r"$\phi$ [rad]"
    assert plots.axis_label("pid.u[2]") == "$u_{2}$ [N]"
    from contarm.distributed.sweep_plots import _param_label, _shown
    assert _param_label("arm.d") == "arm.d [N.s/m]" and _param_label("arm.C_n") == "arm.C_n [1]"
    assert dict(_shown("arm.l[1]"))["final"] == "steady state [m]"
