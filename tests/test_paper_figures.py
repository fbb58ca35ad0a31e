"""The paper's open-loop figures as the specification predicts them with r_h = 5 mm
(docs/model.md sections 7 and 8): the steady states and overshoots of l1 in Fig. 5 air and
water, phi overshooting more than l1 (the plots' way, not the text's), Fig. 4b at 20 N."""
from __future__ import annotations

from typing import Any

import pytest

from contarm import paths
from contarm.analysis.metrics import step_metrics
from contarm.cosim.master import run_scene
from contarm.cosim.scene import load_scene, with_parameters

pytestmark = pytest.mark.skipif(not paths.have_fmus(),
                                reason="build the FMUs first: bash scripts/build.sh")


def metrics(name: str, sets: dict[str, Any] | None = None) -> dict[str, Any]:
    scene = load_scene(paths.scene_file(name))
    if sets:
        scene = with_parameters(scene, sets)
    res = run_scene(scene)
    out = {v: step_metrics(res.time, res.column(v), 0.2) for v in ("arm.l[1]", "arm.phi")}
    out["l2_l3"] = float(abs(res.column("arm.l[2]") - res.column("arm.l[3]")).max())
    return out


@pytest.fixture(scope="module")
def fig5() -> dict[str, dict[str, Any]]:
    return {"air": metrics("fig5_air"), "water": metrics("fig5_water")}


def test_fig5_steady_states_and_overshoots_are_the_plotted_ones(fig5: dict) -> None:
    """l1 settles at about 0.0316 m in air and 0.0310 m in water (the buoyancy against the
    water in the actuators) and overshoots by about 26 % and 5 %: the plotted curves."""
    air, water = fig5["air"]["arm.l[1]"], fig5["water"]["arm.l[1]"]
    assert air.final == pytest.approx(0.0316, abs=3e-4)
    assert water.final == pytest.approx(0.0310, abs=3e-4)
    assert air.final > water.final
    assert air.overshoot == pytest.approx(26.0, abs=1.5)
    assert water.overshoot == pytest.approx(5.0, abs=1.0)


def test_fig5_phi_overshoots_more_than_l1_in_both_media(fig5: dict) -> None:
    """l1 = e + r phi with an overdamped elongation e: l1 overshoots less than phi (the
    plots' order; the paper's text has the opposite, docs/model.md section 8)."""
    for medium in ("air", "water"):
        m = fig5[medium]
        assert m["arm.phi"].overshoot > m["arm.l[1]"].overshoot > 0.0, medium
        assert m["l2_l3"] < 1e-12            # one input: l2 = l3 by symmetry


def test_the_bore_radius_sets_the_overshoot() -> None:
    """The earlier 2.5 mm bore: a lighter arm, clearly smaller overshoots in both media."""
    for name, default in (("fig5_air", 26.0), ("fig5_water", 5.0)):
        light = metrics(name, {"arm.r_h": 0.0025})["arm.l[1]"]
        assert light.overshoot < default - 2.0, name


def test_fig4b_steps_by_20_n(fig5: dict) -> None:
    """Fig. 4b is Fig. 5 air at 20 N instead of 25 N: it settles lower (the spring is about
    linear there, so in proportion to the force, up to the weight's offset)."""
    scene = load_scene(paths.scene_file("fig4b"))
    assert scene.inputs["arm.tau_e[1]"].after == 20.0          # type: ignore[attr-defined]
    m = metrics("fig4b")["arm.l[1]"]
    ratio = m.final / fig5["air"]["arm.l[1]"].final
    assert ratio == pytest.approx(20.0 / 25.0, abs=0.03)


def _closed_loop(name: str, anti_windup: bool) -> Any:
    """A closed-loop scene through the monolithic master (the paper's continuous PID)."""
    scene = with_parameters(load_scene(paths.scene_file(name)), {"pid.anti_windup": anti_windup})
    return run_scene(scene)


def test_fig8_returns_to_zero_with_the_plain_integral() -> None:
    """Fig. 8 with eq. 23's plain integral: once r drops to 0 at 1 s, the integral that the
    ramp built is unwound while u sits at 0, and l returns to 0 (onto its lower limit) within
    about 0.1 s with no force, as the paper plots it. With anti-windup the frozen integral
    keeps a tail of about half a millimetre held by some 0.4 N."""
    res = _closed_loop("fig8_monolithic", False)
    late = res.time >= 1.2
    assert abs(res.column("arm.l[1]")[late]).max() < 1e-6
    assert res.column("pid.u[1]")[late].max() == 0.0
    aw = _closed_loop("fig8_monolithic", True)
    end = aw.time >= 1.4 - 1e-9
    assert 3e-4 < aw.column("arm.l[1]")[end][0] < 1e-3
    assert 0.2 < aw.column("pid.u[1]")[end][0] < 1.0


def test_fig7_has_no_length_overshoot_and_phi_overshoots() -> None:
    """Fig. 7 (section V): zero length overshoot; the bending overshoots from the passive
    extension of l2 and l3."""
    res = _closed_loop("fig7_monolithic", False)
    l1 = step_metrics(res.time, res.column("arm.l[1]"), 0.2)
    phi = step_metrics(res.time, res.column("arm.phi"), 0.2)
    assert l1.overshoot == 0.0 and l1.final == pytest.approx(0.031, abs=2e-4)
    assert phi.overshoot > 1.0
    assert res.column("pid.u[1]").max() == pytest.approx(50.0)    # saturated at first
