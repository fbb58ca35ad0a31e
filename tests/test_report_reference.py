"""Reference solutions (docs/report.md), on shortened horizons so that the test stays fast.

The full references (1 s, rtol 1e-12) are `python -m contarm reference`."""
from __future__ import annotations

import numpy as np
import pytest

from contarm.studies import reference as R
from contarm import paths

pytestmark = pytest.mark.skipif(not paths.have_fmus(),
                                reason="FMUs not built")


def test_fig5_fmu_vs_twin_short():
    """FMU (CVODE) against the numpy twin (Radau) through the input jump, 0.26 s."""
    from contarm.model import twin

    f = R.fig5_fmu(rtol=1e-10, atol=1e-14)
    grid = R.GRID[R.GRID <= 0.26 + 1e-12]
    t, Y, _ = twin.simulate_piecewise(R.WATER, grid, np.zeros(6), [R.T_STEP],
                                      [[0, 0, 0], list(R.TAU_STEP)], rtol=1e-10, atol=1e-14)
    n = len(grid)
    assert np.allclose(f["t"][:n], t)
    assert np.abs(f["l"][:n] - Y[:, :3]).max() < 1e-8


def test_fig7_cosim_equals_monolithic_sampled():
    """The co-simulation and the one-program sampled loop are the same discrete system."""
    stop = 0.21
    a = R.fig7_cosim(step=1e-5, rtol=1e-12, stop=stop)
    b = R.fig7_sampled(h=1e-5, stop=stop)
    assert np.allclose(a["t"], b["t"])
    assert np.abs(a["l"] - b["l"]).max() < 1e-9
    # the step happened: l1 moved
    assert b["l"][-1, 0] > 1e-3


def test_continuous_limit_is_the_sampled_limit():
    """The sampled loop approaches the continuous-time loop, at first order in h."""
    stop = 0.3       # past the saturated phase (u1 = 50 N is the same in both)
    c = R.fig7_continuous(stop=stop)
    e = []
    for h in (4e-5, 2e-5):
        s = R.fig7_sampled(h=h, stop=stop, rtol=1e-10)
        e.append(np.abs(s["l"] - c["l"]).max())
    assert e[1] < e[0]
    assert 1.7 < e[0] / e[1] < 2.3
