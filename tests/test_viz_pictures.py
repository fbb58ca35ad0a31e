"""Pictures of the arm (docs/scenes.md, "Seeing the arm"): the shape panel beside every scene
figure draws the core's shape of the recorded l, the S-curve scene shows an S, animations have the frames
of the chosen speed, and ``run --no-plot`` loads no matplotlib."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from contarm.viz.rundata import load_run
from contarm.viz.shape import arm_shape
from support.build import ROOT
from viz_runs import scene_run


def test_run_no_plot_writes_arm_json_and_loads_no_matplotlib(tmp_path) -> None:
    code = ("import sys; from contarm.cli import main; "
            f"rc = main(['run', 'scenarios/fig5_air.toml', '--no-plot', '--quiet', '--out', "
            f"{str(tmp_path)!r}]); print(rc, 'matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=600, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["0", "False"]
    d = tmp_path / "fig5_air"
    assert not (d / "fig5_air.png").exists()
    info = json.loads((d / "arm.json").read_text())
    assert info["l"] == ["arm.l[1]", "arm.l[2]", "arm.l[3]"] and info["n"] == 1
    run = load_run(d)                                   # every l recorded, the CSV readable
    sh = run.shape_at(np.arange(len(run.time)), 2)
    tip = run.lengths(run.p_tip_names)
    assert np.abs(sh.tip - tip).max() < 1e-13         # the CSV's 15 digits


def _panel(name: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from contarm.viz.snapshots import add_shape_panel

    scene, result, _ = scene_run(name)
    fig, axes = plt.subplots(2, 1)
    ax = add_shape_panel(fig, scene, result)
    return fig, axes, ax, scene, result


def _backbones(ax, n_sec: int) -> list[list[np.ndarray]]:
    """The backbone lines of each snapshot (the lines with a 't = ...' label start one)."""
    shots: list[list[np.ndarray]] = []
    lines = ax.get_lines()
    for k, line in enumerate(lines):
        if str(line.get_label()).startswith("t = "):
            group = [np.column_stack(line.get_data())]
            for other in lines[k + 1:]:
                if len(group) == n_sec:
                    break
                if other.get_linewidth() == line.get_linewidth():
                    group.append(np.column_stack(other.get_data()))
            shots.append(group)
    return shots


def test_scene_figure_panel_draws_the_core_shape() -> None:
    fig, axes, ax, scene, result = _panel("arm3_scurve")
    assert ax is not None and ax.name == "rectilinear"      # planar: in the bending plane
    assert ax.get_aspect() == 1.0                            # equal axis scales
    assert [a.get_subplotspec().colspan.start for a in axes] == [0, 0]   # series on the left
    shots = _backbones(ax, 3)
    assert len(shots) == 6
    labels = [l.get_label() for l in ax.get_lines() if str(l.get_label()).startswith("t = ")]
    alphas = [l.get_alpha() for l in ax.get_lines() if str(l.get_label()).startswith("t = ")]
    assert alphas == sorted(alphas) and alphas[0] < alphas[-1]          # fading in
    assert labels[0] == "t = 0 s" and labels[-1] == f"t = {result.time[-1]:.3g} s"
    l_end = np.array([[result.column(f"arm.l[{k}]")[-1] for k in range(1, 10)]])
    from contarm.viz.record import arm_unit, sections
    unit, n = arm_unit(scene)
    sh = arm_shape(sections(unit, n), l_end, 21)
    for j in range(3):       # the last snapshot: x and z of the backbone (the plane is x-z)
        assert np.abs(shots[-1][j] - sh.backbone[0, j][:, [0, 2]]).max() < 1e-12
    import matplotlib.pyplot as plt
    plt.close(fig)


def _turn(points: np.ndarray) -> float:
    """Signed turning angle [rad] of a plane polyline."""
    d = np.diff(points, axis=0)
    ang = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    return float(ang[-1] - ang[0])


def test_s_curve_is_an_s() -> None:
    """In the drawn final snapshot, sections 1 and 3 turn one way, section 2 the other,
    each by more than 0.2 rad: an S (not a C)."""
    fig, _, ax, _, _ = _panel("arm3_scurve")
    turns = [_turn(b) for b in _backbones(ax, 3)[-1]]
    assert all(abs(t) > 0.2 for t in turns), turns
    assert np.sign(turns[0]) == np.sign(turns[2]) == -np.sign(turns[1]), turns
    first = [_turn(b) for b in _backbones(ax, 3)[0]]
    assert max(abs(t) for t in first) < 1e-9                 # straight at t = 0
    import matplotlib.pyplot as plt
    plt.close(fig)


def test_one_section_panel_and_no_panel_without_an_arm() -> None:
    fig, _, ax, scene, result = _panel("fig5_air")
    assert ax is not None and len(_backbones(ax, 1)) == 6
    import matplotlib.pyplot as plt
    plt.close(fig)
    import dataclasses
    from contarm.viz.snapshots import add_shape_panel
    fig, _ = plt.subplots(1, 1)
    no_arm = dataclasses.replace(scene, units=())
    assert add_shape_panel(fig, no_arm, result) is None and len(fig.axes) == 1
    plt.close(fig)


@pytest.mark.parametrize("speed,fps", [(1.0, 10.0), (2.0, 10.0)])
def test_animation_frames_follow_the_speed(tmp_path, speed: float, fps: float) -> None:
    from PIL import Image

    from contarm.viz.animate import animate, frames_of

    _, result, d = scene_run("arm3_scurve")
    run = load_run(d)
    res = animate(run, tmp_path / "a", speed, fps)
    expect = int(round((result.time[-1] - result.time[0]) * fps / speed)) + 1
    assert res["frames"] == expect
    fr = frames_of(run, speed, fps)
    assert np.allclose(fr.time, result.time[0] + np.arange(expect) * speed / fps, atol=6e-4)
    probe = subprocess.run([shutil.which("ffprobe") or "ffprobe", "-v", "error",
                            "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames,r_frame_rate,codec_name", "-of", "json",
                            str(res["files"]["mp4"])], capture_output=True, text=True,
                           check=True)
    st = json.loads(probe.stdout)["streams"][0]
    assert st["codec_name"] == "h264" and int(st["nb_read_frames"]) == expect
    assert st["r_frame_rate"] == f"{int(fps)}/1"
    with Image.open(res["files"]["gif"]) as im:
        assert im.n_frames == expect
        im.seek(0)
        a = np.asarray(im.convert("RGB"), dtype=int)
        im.seek(im.n_frames - 1)
        b = np.asarray(im.convert("RGB"), dtype=int)
    assert (np.abs(a - b).sum(axis=2) > 60).mean() > 0.002     # the arm moved between them


def test_animate_cli_names_a_missing_run(tmp_path) -> None:
    from contarm.cli import main

    assert main(["animate", str(tmp_path)]) == 2


def test_animation_draws_the_reference_of_a_closed_loop_scene() -> None:
    """fig7: the joint references pid.r drive the arm; the animation's dashed reference is the
    core's shape of the recorded references (straight before the step at 0.2 s, bent after)
    and each frame's drawn lines are the shapes of that frame."""
    from contarm.viz.animate import Scene2D3D, frames_of

    _, result, d = scene_run("fig7_monolithic")
    run = load_run(d)
    assert run.l_ref_names == ["pid.r[1]", "pid.r[2]", "pid.r[3]"]
    fr = frames_of(run, 1.0, 10.0)
    assert fr.reference is not None
    ref_l = run.lengths(run.l_ref_names)[fr.index]
    expect = arm_shape(run.sections, ref_l, fr.shape.xi.size)
    assert np.abs(fr.reference.backbone - expect.backbone).max() < 1e-12
    before, after = fr.time < 0.2, fr.time > 0.25
    assert np.abs(fr.reference.backbone[before, 0, -1, 0]).max() < 1e-12     # straight
    assert np.abs(fr.reference.backbone[after, 0, -1, 0]).min() > 0.01       # bent
    art = Scene2D3D(run, fr, (4.0, 4.0), 50)
    k = len(fr.time) - 1
    art.draw(k)
    u = art.u
    assert u is not None
    drawn = np.column_stack(art.ref_lines[0].get_data())
    assert np.abs(drawn - art._p(fr.reference.backbone[k, 0])).max() < 1e-12
    drawn = np.column_stack(art.backbone[0].get_data())
    assert np.abs(drawn - art._p(fr.shape.backbone[k, 0])).max() < 1e-12
    trail = np.column_stack(art.trail.get_data())
    assert len(trail) == fr.index[k] + 1                       # the tip's path so far
    assert art.stamp.get_text() == f"t = {fr.time[k]:6.3f} s"
    import matplotlib.pyplot as plt
    plt.close(art.fig)


def test_snapshots_are_spaced_along_the_motion() -> None:
    from contarm.viz.snapshots import snapshot_indices

    t = np.linspace(0.0, 1.0, 1001)
    ramp = np.clip((t - 0.2) / 0.1, 0.0, 1.0)          # all motion in [0.2, 0.3]
    l = np.column_stack([0.03 * ramp, np.zeros_like(t), np.zeros_like(t)])
    idx = snapshot_indices(t, l, 6)
    assert idx[0] == 0 and idx[-1] == 1000
    assert np.all((t[idx[1:-1]] >= 0.2) & (t[idx[1:-1]] <= 0.3))
    assert np.allclose(np.diff(l[idx[:-1], 0]), 0.006, atol=3.5e-4)  # equal steps (one sample)
    still = snapshot_indices(t, np.zeros((1001, 3)), 6)            # no motion: even in time
    assert np.allclose(t[still], np.linspace(0.0, 1.0, 6))


def test_run_animate_writes_mp4_and_gif(tmp_path) -> None:
    """`run --animate --speed 4`: a 1 s scene in 0.25 s of video, 25 frames/s: 7 frames."""
    from PIL import Image

    from contarm.cli import main

    assert main(["run", str(ROOT / "scenarios" / "fig5_air.toml"), "--no-plot", "--quiet",
                 "--animate", "--speed", "4", "--out", str(tmp_path)]) == 0
    d = tmp_path / "fig5_air"
    assert (d / "fig5_air.mp4").stat().st_size > 1000
    with Image.open(d / "fig5_air.gif") as im:
        assert im.n_frames == 7


def test_sections_and_arm_json_keep_the_scene_parameters(tmp_path) -> None:
    """Per-section values, shared ones and g_vec elements reach every section; the record
    beside the CSV gives them back (the kinematics as the scene ran)."""
    import dataclasses

    from contarm.cosim.scene import load_scene
    from contarm.model.params import KINEMATICS_MSF, ArmParams
    from contarm.viz.record import arm_unit, read_arm_json, sections, write_arm_json
    from contarm import paths

    scene = load_scene(paths.scene_file("arm3_scurve"))
    unit, n = arm_unit(scene)
    assert n == 3
    unit = dataclasses.replace(unit, parameters={**unit.parameters, "kinematics": KINEMATICS_MSF,
                                                 "k1[2]": 900.0, "L0[3]": 0.12,
                                                 "g_vec[1]": 1.0, "l_start[4]": 0.03})
    ps = sections(unit, n)
    assert [p.kinematics for p in ps] == [KINEMATICS_MSF] * 3
    assert [p.k1 for p in ps] == [ArmParams().k1, 900.0, ArmParams().k1]
    assert [p.L0 for p in ps] == [ArmParams().L0, ArmParams().L0, 0.12]
    # the scene hangs the arm (g_vec[3] = +9.81); g_vec[1] is set here
    assert all(p.g_vec == (1.0, ArmParams().g_vec[1], 9.81) for p in ps)
    assert all(p.in_water for p in ps)
    scene = dataclasses.replace(scene, units=(unit,))
    write_arm_json(scene, tmp_path)
    assert read_arm_json(tmp_path)["sections"] == ps
