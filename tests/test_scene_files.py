"""Scene files: the paper's scenes load; bad files give errors naming the file, the key and
what was expected; signals; metrics."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from contarm import paths
from contarm.cosim import signals as sig
from contarm.analysis.metrics import step_metrics, summary_markdown
from contarm.cosim.scene import SceneError, load_scene

SCENES = ["fig4a", "fig4b", "fig5_air", "fig5_water", "fig7", "fig8", "fig9"]
HAVE_FMUS = paths.have_fmus()

GOOD = '''
stop_time = 1.0
step = 1e-3
[units.arm]
fmu = "arm.fmu"
[units.arm.parameters]
in_water = true
[inputs]
"arm.tau_e[1]" = { type = "step", t0 = 0.2, after = 25.0 }
[record]
variables = ["arm.l[1]"]
'''


def write(tmp_path: Path, text: str, fmu: bool = True) -> Path:
    if fmu:
        (tmp_path / "arm.fmu").write_bytes(b"PK")
    p = tmp_path / "scene.toml"
    p.write_text(text)
    return p


@pytest.mark.skipif(not HAVE_FMUS, reason="build the FMUs first: bash scripts/build.sh")
@pytest.mark.parametrize("name", SCENES)
def test_the_paper_scenes_load(name: str) -> None:
    sc = load_scene(paths.scene_file(name))
    assert sc.name == name
    arm = sc.unit("arm")
    assert arm.parameters["in_water"] is (name not in ("fig4a", "fig4b", "fig5_air"))
    assert arm.parameters["d"] == (0.0 if name == "fig4a" else 15.0)
    closed = name in ("fig7", "fig8", "fig9")
    assert [u.name for u in sc.units] == (["pid", "arm"] if closed else ["arm"])
    assert sc.stop_time == {"fig4a": 1.5, "fig4b": 1.5, "fig8": 1.4}.get(name, 1.0)
    if closed:
        assert sc.step == 1e-5
        r1 = sc.inputs["pid.r[1]"]
        if name == "fig7":
            assert (r1.value(0.1999), r1.value(0.2)) == (0.0, 0.031)
        elif name == "fig8":
            assert all(sc.inputs[f"pid.r[{i}]"].value(0.5) == pytest.approx(0.022)
                       for i in (1, 2, 3))
            assert r1.value(1.0) == 0.0
        else:
            assert r1.value(0.5) == pytest.approx(0.023) and sc.inputs["pid.r[2]"].value(0.5) == 0
    else:
        tau = sc.inputs["arm.tau_e[1]"]
        # 25 N for Fig. 5 (stated); 20 N for Fig. 4 (docs/model.md section 8)
        force = 20.0 if name.startswith("fig4") else 25.0
        assert (tau.value(0.1999), tau.value(0.2)) == (0.0, force)
        assert "arm.tau_e[2]" in sc.inputs and "arm.tau_e[3]" in sc.inputs


def test_good_scene_loads(tmp_path: Path) -> None:
    sc = load_scene(write(tmp_path, GOOD))
    assert sc.name == "scene" and sc.algorithm == "gauss-seidel" and sc.step == 1e-3
    assert sc.unit("arm").parameters == {"in_water": True}


@pytest.mark.parametrize("edit,key,expected", [
    (("step = 1e-3", "stepp = 1e-3"), "'stepp'", "one of the keys"),
    (("step = 1e-3", 'step = "small"'), "'step'", "a finite number, got 'small' (str)"),
    (("step = 1e-3", "step = -1e-3"), "'step'", "a positive number"),
    (("stop_time = 1.0\n", ""), "'stop_time'", "this key to be present"),
    (('fmu = "arm.fmu"', 'fmu = "nothere.fmu"'), "'units.arm.fmu'", "an existing FMU file"),
    (('fmu = "arm.fmu"', 'fmu = "arm.fmu"\nextra = 1'), "'units.arm.extra'", "one of the keys"),
    (("in_water = true", 'in_water = "yes"'), "'units.arm.parameters.in_water'",
     "a finite number or a boolean, got 'yes'"),
    (('type = "step"', 'type = "stair"'), "'inputs.\"arm.tau_e[1]\".type'", "one of constant"),
    (("t0 = 0.2,", "t0 = 0.2, height = 3,"), "'inputs.\"arm.tau_e[1]\".height'",
     "one of the keys"),
    (('variables = ["arm.l[1]"]', 'variables = "arm.l[1]"'), "'record.variables'",
     "a list of strings"),
    (('variables = ["arm.l[1]"]', 'variables = ["pid.u[1]"]'), "'record.variables'",
     "a variable of one of the units arm"),
    (("step = 1e-3", 'step = 1e-3\nalgorithm = "newton"'), "'algorithm'",
     "one of gauss-seidel, jacobi"),
])
def test_bad_scene_names_file_key_and_expectation(tmp_path: Path, edit: tuple[str, str],
                                                  key: str, expected: str) -> None:
    text = GOOD.replace(*edit)
    assert text != GOOD
    path = write(tmp_path, text)
    with pytest.raises(SceneError) as exc:
        load_scene(path)
    msg = str(exc.value)
    assert msg.startswith(str(path) + ": key " + key), msg
    assert expected in msg, msg


def test_bad_toml_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(SceneError, match="no such scene file"):
        load_scene(tmp_path / "none.toml")
    with pytest.raises(SceneError, match="scene.toml: not valid TOML"):
        load_scene(write(tmp_path, "stop_time = = 1"))


def test_python_unit_parameters_checked(tmp_path: Path) -> None:
    text = GOOD + '[units.pid]\npython = "JointPID"\n[units.pid.parameters]\nKq = 1.0\n'
    with pytest.raises(SceneError, match=r"key 'units.pid.parameters.Kq': expected a JointPID "
                                         "parameter: Kp, Ki"):
        load_scene(write(tmp_path, text))


def test_signals() -> None:
    s = sig.Step(t0=0.2, before=1.0, after=3.0)
    assert (s.value(0.19), s.value(0.2), s.derivative(0.3)) == (1.0, 3.0, 0.0)
    r = sig.Ramp(slope=0.044, t0=0.0, t1=1.0, after=0.0)
    assert (r.value(0.5), r.value(0.9999999), r.value(1.0), r.derivative(0.5),
            r.derivative(1.2)) == (0.022, pytest.approx(0.044, rel=1e-5), 0.0, 0.044, 0.0)
    held = sig.Ramp(slope=2.0, t0=1.0, t1=2.0, offset=1.0)
    assert (held.value(0.0), held.value(1.5), held.value(5.0)) == (1.0, 2.0, 3.0)
    t = sig.Table(times=(0.0, 0.5, 1.0), values=(1.0, -1.0, 2.0))
    assert [t.value(x) for x in (-1.0, 0.0, 0.49, 0.5, 0.99, 1.0, 9.0)] == \
        [1.0, 1.0, 1.0, -1.0, -1.0, 2.0, 2.0]
    with pytest.raises(ValueError, match="strictly increasing"):
        sig.Table(times=(0.0, 0.0), values=(1.0, 2.0))
    w = sig.Sines(amplitudes=(1.0, 0.5), frequencies=(1.0, 3.0), phases=(0.0, math.pi / 2),
                  offset=2.0)
    assert w.value(0.25) == pytest.approx(2.0 + 1.0 + 0.5 * math.cos(3 * math.pi / 2))
    assert w.derivative(0.0) == pytest.approx(2 * math.pi)


def test_step_metrics_on_a_known_response() -> None:
    """Second-order step response, zeta = 0.2, wn = 20 rad/s, step at 0.2 s, 0 -> 2."""
    z, wn = 0.2, 20.0
    t = np.linspace(0.0, 3.0, 300001)
    tau = np.clip(t - 0.2, 0.0, None)
    wd = wn * math.sqrt(1 - z * z)
    y = 2.0 * (1 - np.exp(-z * wn * tau) * (np.cos(wd * tau) + z / math.sqrt(1 - z * z)
                                              * np.sin(wd * tau)))
    m = step_metrics(t, y, 0.2)
    assert m is not None
    # overshoot exp(-pi z / sqrt(1 - z^2)) = 52.66 %; final is y(3 s), off by e^-11 only
    assert m.overshoot == pytest.approx(100 * math.exp(-math.pi * z / math.sqrt(1 - z * z)),
                                        rel=1e-4)
    assert m.initial == 0.0 and m.peak == pytest.approx(2 * 1.5266, rel=1e-4)
    # 2 % settling of the envelope: about 4/(z wn) = 1 s; the exact last exit is a bit less
    assert 0.8 < m.settling_time < 1.0
    # rise 10-90 %: computed from the analytic response by root finding
    from scipy.optimize import brentq
    f = lambda s, lev: 2.0 * (1 - math.exp(-z * wn * s) * (math.cos(wd * s) + z / math.sqrt(
        1 - z * z) * math.sin(wd * s))) - lev  # noqa: E731
    rise = brentq(f, 1e-6, 0.09, args=(1.8,)) - brentq(f, 1e-6, 0.05, args=(0.2,))
    assert m.rise_time == pytest.approx(rise, abs=2e-5)
    assert step_metrics(t, np.zeros_like(t), 0.2) is None


def test_summary_has_paper_numbers_beside_ours() -> None:
    text = summary_markdown({"fig5_air": {
        "metrics": {"arm.l[1]": {"overshoot": 20.0, "rise_time": 0.1, "settling_time": 0.3,
                                 "final": 0.03, "initial": 0.0, "peak": 0.036}},
        "paper": {"arm.l[1]": {"overshoot": 25.66}}}})
    row = next(l for l in text.splitlines() if "overshoot" in l and "fig5_air" in l)
    assert "| 20 % | 25.66 % |" in row


@pytest.mark.skipif(not paths.arm3_fmu(check=False).is_file(),
                    reason="build the FMUs first: bash scripts/build.sh")
def test_the_three_section_scenes_load() -> None:
    """Scene (a): every actuator at the bias, one per section driven (sections 1 and 3 up,
    2 down) at 0.2 s; scene (b): three PID units, nine channels, straight -> S -> straight."""
    a = load_scene(paths.scene_file("arm3_scurve"))
    assert [u.name for u in a.units] == ["arm"] and a.unit("arm").fmu.name == "ContinuumArm3.fmu"
    before = [a.inputs[f"arm.tau_e[{k}]"].value(0.1999) for k in range(1, 10)]
    after = [a.inputs[f"arm.tau_e[{k}]"].value(0.2) for k in range(1, 10)]
    assert before == [14.0] * 9
    assert [k + 1 for k in range(9) if after[k] != 14.0] == [1, 4, 7]
    assert after[0] > 14.0 > after[3] and after[6] == after[0]
    assert any(p.x == "arm.p_tip[1]" for p in a.plots)   # the tip path
    b = load_scene(paths.scene_file("arm3_closed_loop"))
    assert [u.name for u in b.units] == ["pid1", "pid2", "pid3", "arm"]
    for j in (1, 2, 3):
        for i in (1, 2, 3):
            k = 3 * (j - 1) + i
            assert b.connections[f"pid{j}.y[{i}]"] == f"arm.l[{k}]"
            assert b.connections[f"arm.tau_e[{k}]"] == f"pid{j}.u[{i}]"
            r = b.inputs[f"pid{j}.r[{i}]"]
            assert r.value(0.4) == r.value(2.5) == 0.02 and r.value(1.0) != 0.02
    assert b.metrics is not None and (b.metrics.step_time, b.metrics.end_time) == (0.5, 2.0)


@pytest.mark.slow
@pytest.mark.skipif(not paths.arm3_fmu(check=False).is_file(),
                    reason="build the FMUs first: bash scripts/build.sh")
def test_the_open_loop_s_curve_settles_hanging_and_topples_upright() -> None:
    """Why scene (a) hangs (docs/scenes.md): hanging from its base the S settles (sections 1
    and 3 bend one way, 2 the other, each by more than 0.2 rad, moving by less than 5 mrad over the last 2 s);
    upright (gravity against the arm) the same drives topple the base section past 1 rad."""
    import dataclasses

    from contarm.cosim.master import run_scene
    from contarm.cosim.scene import with_parameters

    hanging = load_scene(paths.scene_file("arm3_scurve"))
    assert hanging.unit("arm").parameters["g_vec[3]"] == 9.81
    from contarm.analysis.sections import sections   # the references' model of the scene
    assert [p.g_vec for p in sections(hanging)] == [(0.0, 0.0, 9.81)] * 3
    r = run_scene(hanging)
    half = len(r.time) // 2
    for j, theta in ((1, math.pi), (2, 0.0), (3, math.pi)):
        phi = r.column(f"arm.phi[{j}]")
        assert phi[-1] > 0.2 and abs(phi[-1] - phi[half]) < 5e-3, (j, phi[half], phi[-1])
        assert abs(math.cos(r.column(f"arm.theta[{j}]")[-1]) - math.cos(theta)) < 1e-6
    upright = dataclasses.replace(with_parameters(hanging, {"arm.g_vec[3]": -9.81}), stop_time=2.0)
    assert run_scene(upright).column("arm.phi[1]")[-1] > 1.0


@pytest.mark.parametrize("extra,key,expected", [
    ('[metrics]\nstep_time = 0.2\nend_time = 0.1\nvariables = ["arm.l[1]"]\n',
     "'metrics.end_time'", "a time after step_time"),
    ('[[plots]]\nylabel = "z"\nvariables = ["arm.l[1]"]\nx = "arm.l[2]"\n',
     "'plots[0].variables'", "variables listed in record.variables"),
])
def test_path_plots_and_end_times_are_checked(tmp_path: Path, extra: str, key: str,
                                              expected: str) -> None:
    path = write(tmp_path, GOOD + extra)
    with pytest.raises(SceneError) as exc:
        load_scene(path)
    assert key in str(exc.value) and expected in str(exc.value), str(exc.value)
    good = GOOD.replace('variables = ["arm.l[1]"]', 'variables = ["arm.l[1]", "arm.l[2]"]')
    sc = load_scene(write(tmp_path, good + extra.replace("end_time = 0.1", "end_time = 0.5")))
    assert (sc.metrics is None or sc.metrics.end_time == 0.5)
    assert all(p.x in (None, "arm.l[2]") for p in sc.plots)


@pytest.mark.skipif(not HAVE_FMUS, reason="build the FMUs first: bash scripts/build.sh")
@pytest.mark.parametrize("path", sorted(paths.scenarios_dir().glob("*.toml")),
                         ids=lambda p: p.stem)
def test_every_scene_file_fits_its_units(path: Path) -> None:
    """Every scene the repository ships (run by run-all) names only variables its units have,
    connects every input that is not optional, and is otherwise what the master accepts
    before it instantiates anything."""
    from contarm.cosim.plan import check_scene, unit_tables
    scene = load_scene(path)
    check_scene(scene, unit_tables(scene)[1])
