"""Work-precision machinery (docs/report.md) on a few cheap points."""
from __future__ import annotations

import math

import numpy as np
import pytest

from contarm.studies import reference as R
from contarm.studies import workprecision as W
from contarm import paths

pytestmark = pytest.mark.skipif(not paths.arm_fmu(check=False).exists(), reason="arm FMU not built")


@pytest.fixture(scope="module")
def ref():
    f = R.fig5_fmu(rtol=1e-12, atol=1e-14)
    return {"t": f["t"], "l": f["l"], "phi": f["phi"]}


def test_errors_fall_with_the_tolerance(ref):
    a = W._fig5_point("CVODE BDF", "rtol 1e-4", 1e-4, {"rtol": 1e-4, "atol": 1e-7}, 1e-3, ref, 2)
    b = W._fig5_point("CVODE BDF", "rtol 1e-8", 1e-8, {"rtol": 1e-8, "atol": 1e-11}, 1e-3, ref, 2)
    assert b.err_l < a.err_l / 100 and b.err_l < 1e-9
    assert len(a.walls) == 2 and a.wall > 0 and a.rhs > 0


def test_rk4_instability_is_reported(ref):
    p = W._fig5_point("RK4", "1 substep", 1, {"solver": 2, "rk4_substeps": 1}, 1e-3, ref, 1)
    assert math.isinf(p.err_l) and "unstable" in p.note


def test_coarse_run_compared_on_its_own_points(ref):
    sub = W._subgrid(ref, np.round(np.arange(0, 1.0 + 1e-9, 1e-2), 12))
    assert len(sub["t"]) == 101
    p = W._fig5_point("BDF", "step 0.01", 1e-2, {"rtol": 1e-8, "atol": 1e-11}, 1e-2, ref, 1)
    assert p.err_l < 1e-8


def test_plot_and_table(tmp_path, ref):
    pts = [W._fig5_point("CVODE BDF", f"rtol {r:g}", r, {"rtol": r, "atol": 1e-3 * r}, 1e-3,
                         ref, 1) for r in (1e-4, 1e-6)]
    pts.append(W.Point("fig5_water", "msf kinematics", "order 8", 8, 1.7e-6, 1.9e-4, 0.02,
                       [0.02]))
    path = W.plot(pts, tmp_path / "wp.png", "test")
    assert path.stat().st_size > 10000
    assert "| fig5_water | CVODE BDF | rtol 0.0001 |" in W.table(pts)
