"""The monolithic master (contarm/cosim/monolithic.py, algorithm = "monolithic"): both FMUs
through model exchange in one CVODE. It solves the continuous-time closed loop of the report
(the C core and the PID law as one ODE, contarm.studies.reference.fig7_continuous, scipy
Radau at rtol 1e-12) to 1e-8 m; on the arm alone it converges to the co-simulation
interface's solution; state events land on the limits; scenes are checked."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from contarm.cosim.master import MasterError, run_scene
from contarm.cosim.scene import SceneError, load_scene, parse_scene, with_parameters, \
    with_python_pid
from contarm.studies import reference as R

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "scenarios"


@pytest.fixture(scope="module")
def continuous_fig7() -> dict:
    return R.fig7_continuous()


def test_fig7_agrees_with_the_continuous_reference(continuous_fig7: dict) -> None:
    """The scene file as it is (rtol = atol = 1e-8): max |l - l_ref| < 1e-8 m over the 1 ms
    grid, against l ~ 0.03 m; and the time event at the reference step and the state event
    where u1 leaves the 50 N clamp were handled."""
    sc = load_scene(SCENES / "fig7_monolithic.toml")
    res = run_scene(sc)
    L = np.column_stack([res.column(f"arm.l[{i}]") for i in (1, 2, 3)])
    el, ep = R.errors(np.round(res.time, 12), L, R.phi_of(R.WATER, L), continuous_fig7)
    assert el < 1e-8 and ep < 1e-6
    assert res.event_times is not None
    # the step of r1: a time event. (Before it, with r_h = 5 mm, the arm released at l = 0
    # settles onto its lower limit just below, about -7e-8 m in water, and e = r - l changes
    # sign: state events of the e indicator, hence not the first event.)
    early = [t for t in res.event_times if t < 0.2]
    assert 0.2 in list(res.event_times) and all(t < 0.01 for t in early)
    u1 = res.event_values[:, res.names.index("pid.u[1]")]
    leave = [k for k, t in enumerate(res.event_times) if 0.2 < t < 0.3]
    assert leave and abs(u1[leave[0]] - 50.0) < 1e-6      # u_raw = u_max there


def test_the_sampled_loop_is_further_from_the_reference(continuous_fig7: dict) -> None:
    """The co-simulation at 1e-5 s (the sampled PID) is ~6e-7 m off the continuous limit (the
    report's number): the monolithic run is the closer of the two by far."""
    mono = run_scene(load_scene(SCENES / "fig7_monolithic.toml"))
    cs = R.fig7_cosim(step=1e-4, rtol=1e-10, atol=1e-12)
    Lm = np.column_stack([mono.column(f"arm.l[{i}]") for i in (1, 2, 3)])
    em, _ = R.errors(np.round(mono.time, 12), Lm, R.phi_of(R.WATER, Lm), continuous_fig7)
    ec, _ = R.errors(cs["t"], cs["l"], cs["phi"], continuous_fig7)
    assert ec > 100 * em


@pytest.mark.parametrize("scene", ["fig5_air", "fig5_water"])
def test_monolithic_open_loop_converges_to_co_simulation(scene: str) -> None:
    """The arm alone: monolithic (fmpy's CVODE through model exchange) at rtol 1e-12 and
    the co-simulation interface (the FMU's CVODE) at rtol 1e-12 agree to 1e-10 m, and the
    difference shrinks with the tolerance (the same solution)."""
    sc = load_scene(SCENES / f"{scene}.toml")
    cs = run_scene(with_parameters(sc, {"arm.rtol": 1e-12, "arm.atol": 1e-14}))
    errs = []
    for tol in (1e-8, 1e-12):
        mono = run_scene(dataclasses.replace(sc, algorithm="monolithic", rtol=tol, atol=tol))
        assert np.array_equal(mono.time, cs.time)
        errs.append(np.max(np.abs(mono.column("arm.l[1]") - cs.column("arm.l[1]"))))
    assert errs[1] < 1e-10 and errs[1] < errs[0] / 100


def test_fig9_events_locate_the_limit() -> None:
    """Fig. 9 drives l1 into l_max = 0.044 m: a state event there, with l1 = l_max to the
    root finder's precision."""
    res = run_scene(load_scene(SCENES / "fig9_monolithic.toml"))
    l1 = res.event_values[:, res.names.index("arm.l[1]")]
    assert np.min(np.abs(l1 - 0.044)) < 1e-10
    assert res.column("arm.l[1]").max() > 0.044 - 1e-6


@pytest.mark.parametrize("name", ["fig7_monolithic", "fig8_monolithic", "fig9_monolithic"])
def test_scene_files_load(name: str) -> None:
    sc = load_scene(SCENES / f"{name}.toml")
    assert sc.algorithm == "monolithic" and sc.rtol == 1e-8 and sc.atol == 1e-8
    assert with_python_pid(sc) == sc          # the continuous law is the FMU's


def test_python_units_are_refused() -> None:
    sc = load_scene(SCENES / "fig7.toml")
    sc = dataclasses.replace(with_python_pid(sc), algorithm="monolithic")
    with pytest.raises(MasterError, match="runs FMUs only"):
        run_scene(sc)


def test_tolerances_belong_to_the_monolithic_master(tmp_path: Path, build_dir: Path) -> None:
    doc = {"stop_time": 1.0, "step": 1e-3, "rtol": 1e-6,
           "record": {"variables": ["arm.l[1]"]},
           "units": {"arm": {"fmu": str(build_dir / "ContinuumArm.fmu")}}}
    with pytest.raises(SceneError, match="only the monolithic master"):
        parse_scene(doc, tmp_path / "s.toml")
    with pytest.raises(SceneError, match=r"a number in \(0, 1\)"):
        parse_scene({**doc, "algorithm": "monolithic", "rtol": 2.0}, tmp_path / "s.toml")
    sc = parse_scene({**doc, "algorithm": "monolithic"}, tmp_path / "s.toml")
    assert sc.rtol == 1e-6


def test_the_c_right_hand_side_is_the_python_one(monkeypatch: pytest.MonkeyPatch) -> None:
    """build/lib/libcontarm_mono.so (fmu_src/mono/) and the Python loop it replaces give the
    same run bit for bit (same calls, same arithmetic), and the C one is used when built."""
    from contarm.cosim import monolithic

    assert monolithic._mono_library() is not None
    sc = load_scene(SCENES / "fig9_monolithic.toml")
    fast = run_scene(sc)
    monkeypatch.setenv("CONTARM_MONO_PYTHON", "1")
    assert monolithic._mono_library() is None
    slow = run_scene(sc)
    assert np.array_equal(fast.values, slow.values) and fast.steps == slow.steps
    assert np.array_equal(fast.event_times, slow.event_times)


def test_every_signal_form_runs_in_the_c_right_hand_side(monkeypatch: pytest.MonkeyPatch,
                                                         build_dir: Path) -> None:
    """mono_system.c evaluates signals with the Signal FMU's law (signal_law.c) from the
    Signal FMU's parameters, so a table and a sum of sines run in C too, bit for bit as the
    Python loop with contarm/cosim/signals.py."""
    from contarm.cosim import monolithic
    from contarm.cosim.plan import make_plan

    doc = {"name": "signals", "stop_time": 0.3, "step": 1e-3, "algorithm": "monolithic",
           "units": {"arm": {"fmu": str(build_dir / "ContinuumArm.fmu"),
                             "parameters": {"in_water": True}}},
           "inputs": {"arm.tau_e[1]": {"type": "table", "times": [0.0, 0.05, 0.12],
                                       "values": [0.0, 12.0, 4.0]},
                      "arm.tau_e[2]": {"type": "sines", "offset": 3.0, "amplitudes": [2.0],
                                       "frequencies": [7.0], "phases": [0.3]},
                      "arm.tau_e[3]": {"type": "ramp", "t0": 0.1, "t1": 0.2, "slope": 40.0}},
           "record": {"variables": ["arm.l[1]", "arm.l[2]", "arm.l[3]", "arm.tau_e[1]",
                                    "arm.tau_e[2]", "arm.tau_e[3]"]}}
    sc = parse_scene(doc, SCENES / "signals.toml")
    plan = make_plan(sc, [_Described(sc)])
    assert monolithic._CSystem.usable(plan)
    fast = run_scene(sc)
    monkeypatch.setenv("CONTARM_MONO_PYTHON", "1")
    slow = run_scene(sc)
    assert np.array_equal(fast.values, slow.values) and fast.steps == slow.steps
    assert fast.column("arm.tau_e[1]")[60] == 12.0 and fast.column("arm.tau_e[1]")[200] == 4.0


class _Described:
    """The arm's variable table behind the Unit interface, for planning without an instance."""

    def __init__(self, sc) -> None:
        from contarm.cosim.plan import unit_tables

        self.name = "arm"
        self.variables = unit_tables(sc)[1]["arm"]


def test_the_c_system_refuses_an_unknown_signal_parameter() -> None:
    import ctypes

    from contarm.cosim import monolithic

    lib = monolithic._mono_library()
    system = lib.mono_new(1, None)
    try:
        fns = (ctypes.c_void_p * 6)()
        vr = (ctypes.c_uint * 1)(1)
        assert lib.mono_set_unit(system, 0, fns, None, 0, 0, 1, vr) == 0

        def add(**params: float) -> int:
            names = (ctypes.c_char_p * len(params))(*[k.encode() for k in params])
            values = (ctypes.c_double * len(params))(*params.values())
            return lib.mono_add_signal(system, 0, 0, len(params), names, values)
        assert add(kind=1.0, t0=0.1, after=2.0) == 0
        assert add(kind=1.0, t_zero=0.1) == -1              # no such parameter
        assert add(kind=9.0) == -1                          # outside the table's range
        assert lib.mono_add_signal(system, 0, 0, 1, (ctypes.c_char_p * 1)(b"times[0]"),
                                   (ctypes.c_double * 1)(1.0)) == -1   # 1-based elements
    finally:
        lib.mono_free(system)


def test_fmpy_model_exchange_still_works_after_a_monolithic_run() -> None:
    """The monolithic master types SUNDIALS functions of its own: retyping fmpy's (the objects
    that getattr on the library returns) made fmpy's own CVODE refuse its callbacks in the same
    process (ctypes.ArgumentError in CVodeInit)."""
    from fmpy import simulate_fmu

    run_scene(load_scene(SCENES / "fig9_monolithic.toml"))
    res = simulate_fmu(str(ROOT / "build" / "ContinuumArm.fmu"), fmi_type="ModelExchange",
                       stop_time=0.01, output_interval=1e-3, output=["l[1]"])
    assert len(res) >= 10
