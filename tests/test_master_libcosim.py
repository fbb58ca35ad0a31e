"""The Fig. 5 water scene in a second, independent master (libcosim through libcosimpy)
matches the fmpy master to 1e-9."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from contarm import paths
from contarm.cosim.master import MasterError, run_scene
from contarm.cosim.scene import load_scene, with_parameters

import libcosimpy  # noqa: F401  -- installed by scripts/setup.sh; a missing one fails here

from contarm.cosim.libcosim import run_libcosim

pytestmark = pytest.mark.skipif(not paths.arm_fmu(check=False).is_file(),
                                reason="build the FMUs first: bash scripts/build.sh")


def test_fig5_water_in_libcosim_matches_fmpy() -> None:
    # tight tolerances so that the comparison measures the masters, not CVODE's step choice
    # (both call the same FMU; at rtol 1e-6 the two step sequences differ by ~2e-8 m);
    # rollback off: the fmpy master would otherwise call fmi2GetFMUstate before every step
    sc = with_parameters(load_scene(paths.scene_file("fig5_water")),
                         {"arm.rtol": 1e-12, "arm.atol": 1e-14})
    cos = run_libcosim(sc)
    ref = run_scene(dataclasses.replace(sc, rollback=False))
    assert len(cos["time"]) == 1000
    np.testing.assert_allclose(cos["time"], ref.time[1:], rtol=0, atol=1e-12)
    for v in ("arm.l[1]", "arm.l[2]", "arm.l[3]"):
        assert np.abs(cos[v] - ref.column(v)[1:]).max() <= 1e-9, v
    assert np.abs(cos["arm.phi"] - ref.column("arm.phi")[1:]).max() <= 1e-9
    # and the run is the real step response: l1 rises to about 0.03 m after 0.2 s
    assert abs(cos["arm.l[1]"][198]) < 1e-4 and 0.028 < cos["arm.l[1]"][-1] < 0.033


def test_libcosim_rejects_signals_it_cannot_apply() -> None:
    sc = load_scene(paths.scene_file("fig9"))      # a ramp reference
    with pytest.raises(MasterError, match="only piecewise-constant signals"):
        run_libcosim(sc)
