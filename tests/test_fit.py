"""Calibration (contarm.distributed.fit): targets, measured series, bounds, the confidence
intervals' arithmetic, and fits on a real LocalCluster that recover known parameters."""
from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from contarm import paths
from contarm.analysis.metrics import scene_metrics
from contarm.cli import main
from contarm.cosim.master import run_scene
from contarm.cosim.scene import Scene, load_scene, with_parameters
from contarm.distributed.cluster import Executor
from contarm.distributed.fit import (FitError, Problem, column_name, confidence, fit,
                                     parameter_bounds, parse_target, read_measured, synthetic,
                                     write_measured)

needs_fmus = pytest.mark.skipif(not paths.have_fmus(),
                                reason="build the FMUs first: bash scripts/build.sh")
NOISE = {"arm.l[1]": 2e-4, "arm.l[2]": 2e-4, "arm.l[3]": 2e-4, "arm.phi": 5e-3}


def short(name: str, stop: float) -> Scene:
    return dataclasses.replace(load_scene(paths.scene_file(name)), stop_time=stop)


def test_targets() -> None:
    t = parse_target("fig5_water:arm.l[1].overshoot=6.9%", "other")
    assert (t.scene, t.variable, t.metric, t.value) == ("fig5_water", "arm.l[1]", "overshoot",
                                                        6.9)
    assert t.sigma == pytest.approx(0.345)            # 5 % of the value by default
    t = parse_target("arm.phi.final=2.08±0.01", "fig5_air")
    assert (t.scene, t.variable, t.metric, t.value, t.sigma) == \
        ("fig5_air", "arm.phi", "final", 2.08, 0.01)
    assert parse_target("arm.l[1].overshoot=0+-0.5", "s").sigma == 0.5
    for bad, match in (("arm.l[1].speed=1", "metric one of"), ("arm.l[1].overshoot", "expected"),
                       ("arm.l[1].overshoot=0", "uncertainty must be > 0"),
                       ("arm.l[1].overshoot=x", "not a number")):
        with pytest.raises(FitError, match=match):
            parse_target(bad, "s")


def test_measured_column_names(tmp_path: Path) -> None:
    assert [column_name(h) for h in ("l[1]", "arm.l[2]", "l3", "arm.phi [rad]", "phi",
                                     "time [s]")] == \
        ["arm.l[1]", "arm.l[2]", "arm.l[3]", "arm.phi", "arm.phi", "arm.time"]
    f = tmp_path / "m.csv"
    f.write_text("time [s],arm.l[1] [m],phi\n0,0,0\n0.1,0.01,1\n0.2,0.03,2\n")
    ms = read_measured(f, "fig5_water", {"arm.phi": 0.01})
    assert list(ms.columns) == ["arm.l[1]", "arm.phi"]
    assert ms.sigma == {"arm.l[1]": pytest.approx(0.03), "arm.phi": 0.01}  # default: range
    f.write_text("time,l1\n0,0\n0,1\n0.1,2\n")
    with pytest.raises(FitError, match="times must increase"):
        read_measured(f, "s")


@needs_fmus
def test_bounds_come_from_the_variable_table() -> None:
    scene = load_scene(paths.scene_file("fig7"))
    for name in ("arm.C_n", "arm.C_top", "arm.d", "arm.k1"):
        lo, hi, where = parameter_bounds(scene, name)
        assert (lo, hi) == (0.0, math.inf) and where != "none", name
    assert parameter_bounds(scene, "pid.Kp")[:2] == (0.0, math.inf)    # gains >= 0
    with pytest.raises(FitError, match="not a parameter"):
        parameter_bounds(scene, "arm.phi")


def test_confidence_intervals_of_a_linear_model() -> None:
    """y = a + b t + noise: the intervals are the textbook ones, s^2 (J^T J)^-1; a column
    that repeats another is not identified."""
    rng = np.random.default_rng(0)
    t = np.linspace(0, 1, 40)
    J = np.column_stack([np.ones_like(t), t])
    r = rng.normal(0, 0.3, t.size)
    cost = 0.5 * float(r @ r)
    stderr, half, corr, ident, s2, dof, sv = confidence(J, cost)
    want_s2 = float(r @ r) / (40 - 2)
    want = np.sqrt(np.diag(want_s2 * np.linalg.inv(J.T @ J)))
    assert dof == 38 and s2 == pytest.approx(want_s2) and ident == [True, True]
    np.testing.assert_allclose(stderr, want, rtol=1e-10)
    from scipy.stats import t as student
    np.testing.assert_allclose(half, student.ppf(0.975, 38) * want, rtol=1e-10)
    assert corr[0, 1] == pytest.approx(-np.sqrt(3) / 2, abs=0.05)
    stderr, _, _, ident, _, _, sv = confidence(np.column_stack([J, 2 * J[:, 1]]), cost)
    assert ident == [True, False, False] and np.isinf(stderr[1:]).all() and sv[-1] < 1e-9


@needs_fmus
def test_fit_recovers_synthetic_parameters(dask_executor: Executor) -> None:
    """A series of the model at C_n = 0.8, d = 12 with Gaussian noise, fitted from the
    defaults on the cluster: the truth lies within 3 standard errors in every draw and
    inside the 95 % interval in at least half of six (both parameters at once; with
    r_h = 5 mm 3 of these 6 draws, chance ~0.9 each); s^2 matches the noise (docs/results/
    calibration.md counts the coverage over more draws)."""
    scene = short("fig5_water", 0.5)
    truth = {"arm.C_n": 0.8, "arm.d": 12.0}
    x_true = np.array(list(truth.values()))
    times = np.arange(0.0, 0.5 + 1e-9, 4e-3)
    inside = 0
    for seed in range(6):
        ms = synthetic(scene, truth, times, NOISE, seed)
        res = fit(Problem.build(list(truth), {scene.name: scene}, [], [ms]), dask_executor)
        z = (res.x - x_true) / res.stderr
        assert np.all(np.abs(z) < 3.0), (seed, z)
        assert 0.7 < res.s2 < 1.4 and res.identified == [True, True]
        assert np.all(res.ci_high - res.ci_low < 0.05 * x_true)    # the data pin them down
        inside += bool(np.all((res.ci_low <= x_true) & (x_true <= res.ci_high)))
    assert inside >= 3


@needs_fmus
def test_fit_to_a_target_metric(dask_executor: Executor) -> None:
    """The l1 overshoot that C_n = 0.5 makes, as a target: the fit finds C_n = 0.5."""
    scene = short("fig5_water", 0.5)
    res0 = run_scene(with_parameters(scene, {"arm.C_n": 0.5}))
    os_ = scene_metrics(res0.time, {"arm.l[1]": res0.column("arm.l[1]")}, 0.2)["arm.l[1]"]
    assert os_ is not None
    target = parse_target(f"arm.l[1].overshoot={os_['overshoot']!r}±0.01", scene.name)
    problem = Problem.build(["arm.C_n"], {scene.name: scene}, [target], [])
    res = fit(problem, dask_executor)
    assert res.x[0] == pytest.approx(0.5, rel=2e-3)
    assert abs(res.residuals[0]) < 0.05 and res.dof == 0 and res.s2 == 1.0
    assert res.ci_low[0] < 0.5 < res.ci_high[0]


@needs_fmus
def test_underdetermined_fit_says_not_identified(dask_executor: Executor) -> None:
    """Two parameters, one target: a direction the target does not see."""
    scene = short("fig5_water", 0.5)
    problem = Problem.build(["arm.C_n", "arm.C_top"], {scene.name: scene},
                            [parse_target("arm.l[1].overshoot=5±0.1", scene.name)], [])
    res = fit(problem, dask_executor, max_nfev=10)
    assert res.identified == [False, False] and np.isinf(res.stderr).all()


@needs_fmus
def test_fit_command_with_a_measured_csv(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    scene = short("fig5_water", 0.4)
    ms = synthetic(scene, {"arm.C_n": 0.7, "arm.k1": 650.0}, np.arange(0, 0.4 + 1e-9, 4e-3),
                   {"arm.l[1]": 2e-4, "arm.l[2]": 2e-4, "arm.l[3]": 2e-4}, seed=5)
    data = write_measured(ms, tmp_path / "meas.csv")
    out = tmp_path / "fit"
    assert main(["fit", str(paths.scene_file("fig5_water")), "--out", str(out), "--stop", "0.4",
                 "--param", "arm.C_n,arm.k1", "--data", str(data), "--sigma", "l1=2e-4",
                 "--sigma", "l2=2e-4", "--sigma", "l3=2e-4", "--workers", "0", "--quiet"]) == 0
    got = json.loads((out / "fit.json").read_text())
    assert got["names"] == ["arm.C_n", "arm.k1"]
    for v, want, lo, hi in zip(got["x"], (0.7, 650.0), got["ci_low"], got["ci_high"]):
        assert abs(v - want) < 0.02 * want and lo < v < hi
    assert (out / "fit.png").stat().st_size > 10_000 and "| `arm.k1` |" in \
        (out / "fit.md").read_text()
    assert "| `arm.C_n` | 1.2 |" in capsys.readouterr().out
    assert main(["fit", str(paths.scene_file("fig5_water")), "--out", str(out),
                 "--param", "arm.C_n", "--workers", "0"]) == 2
    assert "give --target metrics or --data" in capsys.readouterr().err
