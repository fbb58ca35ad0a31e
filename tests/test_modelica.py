"""The Modelica library modelica/ContinuumArm.

Checked with rumoca (a Modelica compiler from PyPI): every file parses without a diagnostic,
every model and block compiles to a balanced DAE, and Controllers.JointPID, simulated on driven
inputs (Examples.JointPIDDriven), agrees with an independent integration of the same
continuous law (scipy) and is the limit of the JointPID FMU's sampled law as its step shrinks.
rumoca cannot execute external C functions, so the models with the C core are compiled, not
simulated, here; their C entry points are tested from C (tests/c/test_contarm_modelica.c, under
the sanitizers) and through the library's binary linked as a tool links it
(tests/c/modelica_link_host.c), against the core bit for bit.
"""
from __future__ import annotations

import dataclasses
import re
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest
import rumoca  # scripts/setup.sh installs it: a missing checker fails here, it is not skipped
from scipy.integrate import solve_ivp

from contarm import paths
from contarm.control.pid import PID_PARAM_ROWS, JointPID, PIDParams
from contarm.cosim.master import run_scene
from contarm.cosim.scene import load_scene
from contarm.model import core
from contarm.model.params import ARM_PARAM_ROWS, ArmParams
from support import build

ROOT = Path(__file__).resolve().parents[1]
LIB = ROOT / "modelica" / "ContinuumArm"
RESOURCES = LIB / "Resources"
GEN = build.BIN / "gen_modelica"
CTEST = build.BIN / "contarm_modelica_ctest"
ARCHIVE = RESOURCES / "Library" / "linux64" / "libcontarm_modelica.a"

# every class definition of a file: (prefixes, kind, name)
CLASS_RE = re.compile(r"^[ \t]*(?:(?:partial|pure|impure|encapsulated|final)[ \t]+)*"
                      r"(package|model|block|function|connector|record|type)[ \t]+(\w+)"
                      r"[ \t]*(?=[\"=\n])", re.M)


def mo_files() -> list[Path]:
    return sorted(LIB.rglob("*.mo"))


def class_name(path: Path) -> str:
    """The full name of the class a file defines (package.mo: its directory's package)."""
    parts = list(path.relative_to(LIB.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "package" else parts)


def classes_of_kind(*kinds: str) -> list[str]:
    """Full names of the non-partial top-level classes of these kinds, one per file."""
    names = []
    for f in mo_files():
        text = f.read_text()
        m = CLASS_RE.search(text)
        if m and m.group(1) in kinds and not re.search(r"^[ \t]*partial\s", text, re.M):
            names.append(class_name(f))
    return names


@pytest.fixture(scope="module")
def session() -> Any:
    return rumoca.Session(roots=[str(LIB.parent)])


def load(session: Any, model: str) -> Any:
    return session.load(str(LIB / "package.mo"), model=model)


# ---- structure -------------------------------------------------------------------------------

def test_every_file_parses_without_diagnostics() -> None:
    problems = {str(f.relative_to(LIB)): [(d.level, d.message) for d in rumoca.validate(str(f))]
                for f in mo_files()}
    assert {k: v for k, v in problems.items() if v} == {}


@pytest.mark.parametrize("model", classes_of_kind("model", "block"))
def test_every_model_and_block_compiles_balanced(session: Any, model: str) -> None:
    m = load(session, model)  # raises CompileError with rumoca's diagnostics
    structure = m.structure()
    assert structure.is_balanced and structure.n_equations == structure.n_unknowns, model


def test_the_examples_and_components_are_all_compiled() -> None:
    # the parametrized test above must not silently lose the classes that matter
    assert {"ContinuumArm.Components.Section", "ContinuumArm.Controllers.JointPID",
            "ContinuumArm.Examples.Fig5Water", "ContinuumArm.Examples.Fig7",
            "ContinuumArm.Examples.JointPIDDriven"} <= set(classes_of_kind("model", "block"))


def test_package_order_lists_each_class_once() -> None:
    for order in LIB.rglob("package.order"):
        here = order.parent
        listed = order.read_text().split()
        present = sorted([f.stem for f in here.glob("*.mo") if f.name != "package.mo"]
                         + [d.name for d in here.iterdir() if (d / "package.mo").exists()])
        assert sorted(listed) == present and len(set(listed)) == len(listed), order
    for package in LIB.rglob("package.mo"):
        assert (package.parent / "package.order").exists(), package


def test_every_class_is_documented() -> None:
    for f in mo_files():
        text = f.read_text()
        assert len(CLASS_RE.findall(text)) == text.count("Documentation(info="), f
        within, first = re.search(r"^within\s*([\w.]*);", text, re.M), CLASS_RE.search(text)
        assert within is not None and first is not None, f"{f}: no within clause or class"
        assert ".".join(x for x in (within.group(1), first.group(2)) if x) == class_name(f), f


def test_version_is_the_project_version() -> None:
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert f'version="{version}"' in (LIB / "package.mo").read_text()


def test_no_binary_is_committed() -> None:
    tracked = subprocess.run(["git", "ls-files", str(RESOURCES)], cwd=ROOT, capture_output=True,
                             text=True, check=True).stdout.split()
    assert tracked == ["modelica/ContinuumArm/Resources/Include/contarm_modelica.h"]


# ---- one source of truth for the parameters ---------------------------------------------------

@pytest.mark.parametrize("what,committed", [("types", LIB / "Types.mo"),
                                            ("parameters", LIB / "Components" / "BaseClasses"
                                             / "ArmParameters.mo")])
def test_generated_files_are_current(tmp_path: Path, what: str, committed: Path) -> None:
    fresh = tmp_path / committed.name
    subprocess.run([str(GEN), what, str(fresh)], check=True)
    assert fresh.read_bytes() == committed.read_bytes(), \
        "regenerate: cmake --build build --target update_generated"


def packed_expression() -> list[str]:
    text = (LIB / "Components" / "BaseClasses" / "ArmParameters.mo").read_text()
    body = re.search(r"packed\[(\d+)\] = \{(.*?)\}", text, re.S)
    assert body is not None
    items = [x.strip() for x in body.group(2).split(",")]
    assert len(items) == int(body.group(1))
    return items


def test_packed_vector_is_the_table_in_order() -> None:
    want = []
    for row in ARM_PARAM_ROWS:
        for i in range(row.count):
            if row.kind == "boolean":
                want.append(f"if {row.name} then 1 else 0")
            elif row.kind == "enumeration":
                want.append(f"Integer({row.name}) - 1")
            else:
                want.append(f"{row.name}[{i + 1}]" if row.count > 1 else row.name)
    assert packed_expression() == want
    header = (RESOURCES / "Include" / "contarm_modelica.h").read_text()
    assert f"#define CONTARM_MO_NP {len(want)}\n" in header


def test_section_parameters_are_the_table_rows(session: Any) -> None:
    """rumoca's reading of Section's parameters: the names, order, sizes, units, lower bounds
    and (scalar) defaults of the core's table."""
    params = load(session, "ContinuumArm.Components.Section").parameters
    assert params.names[:len(ARM_PARAM_ROWS)] == [row.name for row in ARM_PARAM_ROWS]
    defaults = ArmParams()
    for row in ARM_PARAM_ROWS:
        info = params[row.name]
        assert info.dims == ([row.count] if row.count > 1 else []), row.name
        assert (info.unit or "") == row.unit, row.name
        if row.kind in ("real", "integer"):
            assert info.min == row.lo, row.name
        if row.count == 1:
            value = float(getattr(defaults, row.name))
            # an enumeration's value is its literal's index from 1
            assert info.value == (value + 1 if row.kind == "enumeration" else value), row.name


def test_joint_pid_parameters_are_the_pid_table(session: Any) -> None:
    params = load(session, "ContinuumArm.Controllers.JointPID").parameters
    defaults = PIDParams()
    for row in PID_PARAM_ROWS:
        info = params[row.name]
        assert (info.unit or "") == row.unit, row.name
        if row.name != "T_f":  # must be > 0 in continuous time (docs/modelica.md)
            assert info.value == float(getattr(defaults, row.name)), row.name
    assert params["T_f"].value > 0


# ---- the C entry points -----------------------------------------------------------------------

def test_entry_points_under_address_and_undefined_behaviour_sanitizers() -> None:
    assert CTEST.exists(), f"{CTEST} missing: run `bash scripts/build.sh`"
    run = subprocess.run([str(CTEST)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-4000:]
    assert "all checks passed" in run.stdout


def test_external_names_are_the_header_functions() -> None:
    header = (RESOURCES / "Include" / "contarm_modelica.h").read_text()
    declared = set(re.findall(r"^int (contarm_mo_\w+)\(", header, re.M))
    called = set(re.findall(r'external "C" status = (contarm_mo_\w+)\(',
                            (LIB / "Functions" / "Internal.mo").read_text()))
    assert declared == called == {"contarm_mo_check", "contarm_mo_qddot", "contarm_mo_shape",
                                  "contarm_mo_tip", "contarm_mo_energy"}


def pack(p: ArmParams) -> list[float]:
    values: list[float] = []
    for row in ARM_PARAM_ROWS:
        v = getattr(p, row.name)
        values.extend(float(x) for x in (v if row.count > 1 else [v]))
    return values


@pytest.fixture(scope="module")
def link_host(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The host built as a tool builds a model: the header, the archive, the plain compiler."""
    if not sys.platform.startswith("linux"):
        pytest.skip("the library is built for linux64 only")
    assert ARCHIVE.exists(), f"{ARCHIVE} missing: run `bash scripts/build.sh`"
    exe = tmp_path_factory.mktemp("host") / "modelica_link_host"
    subprocess.run(["cc", "-std=c99", "-O2", str(ROOT / "tests" / "c" / "modelica_link_host.c"),
                    "-I", str(RESOURCES / "Include"), "-L", str(ARCHIVE.parent),
                    "-lcontarm_modelica", "-lm", "-o", str(exe)], check=True)
    return exe


def host_run(exe: Path, p: ArmParams, q: list[float], qdot: list[float],
             tau: list[float]) -> dict[str, tuple[int, list[float]]]:
    args = [repr(x) for x in pack(p) + q + qdot + tau]
    out = subprocess.run([str(exe), *args], capture_output=True, text=True, check=True).stdout
    result = {}
    for line in out.splitlines():
        name, status, *values = line.split()
        result[name] = (int(status), [float(v) for v in values])
    return result


@pytest.mark.parametrize("changes", [{}, {"d": 15.0, "in_water": True},
                                     {"in_water": True, "added_mass": True, "kinematics": 1,
                                      "limit_law": 1, "n_quad": 9}])
def test_linked_library_equals_the_core_bit_for_bit(link_host: Path,
                                                    changes: dict[str, Any]) -> None:
    p = ArmParams().with_(**changes)
    arm = core.Arm(p)
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = rng.uniform(-0.01, 0.05, 3).tolist()
        qdot = rng.uniform(-0.5, 0.5, 3).tolist()
        tau = rng.uniform(0.0, 50.0, 3).tolist()
        got = host_run(link_host, p, q, qdot, tau)
        energy = arm.energy(q, qdot)
        assert got["check"] == (0, [])
        assert got["qddot"] == (0, arm.qddot(q, qdot, tau).tolist())
        assert got["shape"] == (0, list(arm.shape(q)))
        assert got["tip"] == (0, arm.pose(q, 1.0)[1].tolist())
        assert got["energy"] == (0, [energy["E_kin"], energy["E_pot"]])


def test_linked_library_reports_invalid_parameters(link_host: Path) -> None:
    got = host_run(link_host, ArmParams().with_(L0=-1.0, n_quad=2), [0.0] * 3, [0.0] * 3,
                   [0.0] * 3)
    assert got["check"] == (2, [])
    assert got["qddot"][0] == 2 and all(np.isnan(got["qddot"][1]))


def test_rumoca_cannot_run_the_c_core(session: Any) -> None:
    """What docs/modelica.md says: rumoca compiles the models with the C core, never runs them."""
    m = load(session, "ContinuumArm.Examples.Fig5Water")
    with pytest.raises(rumoca.SimulationError, match="cannot execute"):
        m.simulate(t=(0.0, 0.01), dt=1e-3)


# ---- Controllers.JointPID on driven inputs ----------------------------------------------------

# Examples.JointPIDDriven: its parameters and inputs, written again here (an independent reading)
PID: dict[str, float] = dict(Kp=2e4, Ki=4e4, Kd=1e2, u_min=0.0, u_max=50.0, T_f=2e-3)
T0, R1, A, W, T_END = 0.05, 0.031, 12.0, 40.0, 0.5


def driven_inputs(t: float) -> tuple[np.ndarray, np.ndarray]:
    s = max(t - T0, 0.0)
    r = np.array([R1, -R1, 0.0]) if t >= T0 else np.zeros(3)
    y1 = R1 * (1.0 - np.exp(-A * s) * (np.cos(W * s) + A / W * np.sin(W * s)))
    return r, np.array([y1, -y1, 0.002 * np.sin(30.0 * t)])


def continuous_law(t: float, z: np.ndarray, anti_windup: bool = True
                   ) -> tuple[np.ndarray, np.ndarray]:
    """(dz/dt, u) of the continuous law, z = (x, I): the equations of docs/modelica.md."""
    x, integral = z[:3], z[3:]
    r, y = driven_inputs(t)
    e = r - y
    d = PID["Kd"] / PID["T_f"] * (e - x)
    u_raw = PID["Kp"] * e + PID["Ki"] * integral + d
    windup = (((u_raw > PID["u_max"]) & (PID["Ki"] * e > 0))
              | ((u_raw < PID["u_min"]) & (PID["Ki"] * e < 0))) & anti_windup
    dz = np.concatenate([(e - x) / PID["T_f"], np.where(windup, 0.0, e)])
    return dz, np.clip(u_raw, PID["u_min"], PID["u_max"])


def scipy_outputs(times: np.ndarray, anti_windup: bool = True) -> np.ndarray:
    """u at the times, integrated by DOP853 (rtol 1e-12) in two pieces: before and from the
    reference step, so that no step straddles the jump."""
    def rhs(t: float, z: np.ndarray) -> np.ndarray:
        return continuous_law(t, z, anti_windup)[0]
    r0, y0 = driven_inputs(0.0)
    z0 = np.concatenate([r0 - y0, np.zeros(3)])  # x(0) = v(0): no derivative kick
    first = solve_ivp(rhs, (0.0, T0), z0, method="DOP853", rtol=1e-12, atol=1e-14,
                      dense_output=True)
    second = solve_ivp(rhs, (T0, T_END), first.y[:, -1], method="DOP853", rtol=1e-12,
                       atol=1e-14, dense_output=True, max_step=1e-3)
    return np.array([continuous_law(t, (first if t < T0 else second).sol(t), anti_windup)[1]
                     for t in times])


def sampled_outputs(times: np.ndarray, h: float) -> np.ndarray:
    """u at the times from the FMU's sampled law (contarm.control.pid, the C law operation for
    operation) with communication step h: inputs sampled at t_k = k h, held over the step."""
    steps = np.rint(times / h).astype(int)
    assert np.allclose(steps * h, times, atol=h / 2 + 1e-12)
    need, got = set(steps.tolist()), {}
    pid = JointPID(PIDParams(**PID))  # type: ignore[arg-type]  # the float fields only
    for k in range(int(round(T_END / h)) + 1):
        pid.set_inputs(*driven_inputs(k * h))
        if k in need:
            got[k] = pid.outputs()
        pid.do_step(h)
    return np.array([got[k] for k in steps])


@pytest.fixture(scope="module")
def rumoca_pid(session: Any) -> dict[str, np.ndarray]:
    m = load(session, "ContinuumArm.Examples.JointPIDDriven")
    res = m.simulate(t=(0.0, T_END), dt=1e-3,
                     config=rumoca.SimConfig(solver="bdf", rtol=1e-10, atol=1e-12))
    t = np.asarray(res.time)
    # drop the points where the output jumps (the left and right limits at the reference
    # step share one time): u is continuous everywhere else
    keep = np.abs(t - T0) > 1e-12
    out = {"time": t[keep]}
    for name in ("u", "u_raw", "I"):
        out[name] = np.array([np.asarray(res[f"pid.{name}[{i}]"]) for i in (1, 2, 3)]).T[keep]
    out["windup"] = np.array([np.asarray(res[f"pid.windup[{i}]"]) for i in (1, 2, 3)]).T[keep]
    return out


def test_driven_inputs_exercise_both_clamps_and_the_anti_windup(
        rumoca_pid: dict[str, np.ndarray]) -> None:
    u, windup = rumoca_pid["u"], rumoca_pid["windup"] != 0
    for ch in (0, 1):
        assert np.any(windup[:, ch] & (u[:, ch] == PID["u_max"])), ch
        assert np.any(windup[:, ch] & (u[:, ch] == PID["u_min"])), ch
        assert np.any((u[:, ch] > PID["u_min"]) & (u[:, ch] < PID["u_max"])), ch


def test_joint_pid_equals_an_independent_integration(rumoca_pid: dict[str, np.ndarray]) -> None:
    """rumoca (BDF, rtol 1e-10) against DOP853 at rtol 1e-12: 3e-7 N apart where measured;
    1e-5 N (2e-7 of the output range) leaves a margin for either solver's error and still
    tells a law with another integral apart by 4 orders of magnitude (the next check)."""
    t = rumoca_pid["time"]
    reference = scipy_outputs(t)
    assert np.abs(rumoca_pid["u"] - reference).max() < 1e-5
    without_anti_windup = scipy_outputs(t, anti_windup=False)
    assert np.abs(rumoca_pid["u"] - without_anti_windup).max() > 1.0


def test_joint_pid_is_the_limit_of_the_sampled_law(rumoca_pid: dict[str, np.ndarray]) -> None:
    """The FMU's law samples the inputs and integrates the integral by h e: first order in h.
    Its distance to the continuous block halves with h (measured 1.08, 0.44, 0.23 N at h = 4, 2,
    1e-5 s) and at h = 2e-5 s is below 1 % of u_max."""
    t, u = rumoca_pid["time"], rumoca_pid["u"]
    coarse = np.abs(sampled_outputs(t, 4e-5) - u).max()
    fine = np.abs(sampled_outputs(t, 2e-5) - u).max()
    assert 1.6 < coarse / fine < 2.6, (coarse, fine)
    assert fine < 0.01 * PID["u_max"]


# ---- the examples are the scenes -------------------------------------------------------------

@pytest.mark.parametrize("model,scene", [("Fig5Water", "fig5_water"), ("Fig7", "fig7")])
def test_examples_are_the_scenes(session: Any, model: str, scene: str) -> None:
    """The scene's parameters (rumoca's values of the example), stop time and step input."""
    spec = tomllib.loads((ROOT / "scenarios" / f"{scene}.toml").read_text())
    params = load(session, f"ContinuumArm.Examples.{model}").parameters
    for unit, table in spec["units"].items():
        for name, value in table.get("parameters", {}).items():
            assert params[f"{unit}.{name}"].value == float(value), (unit, name)
    text = (LIB / "Examples" / f"{model}.mo").read_text()
    assert f"StopTime={float(spec['stop_time'])}" in text
    steps = {k: v for k, v in spec["inputs"].items() if isinstance(v, dict)}
    assert len(steps) == 1
    (target, step), = steps.items()
    unit, var = target.split(".")
    name, index = var.rstrip("]").split("[")
    values = ["0.0"] * 3
    values[int(index) - 1] = f"if time >= {step['t0']} then {float(step['after'])} else " \
                             f"{float(step['before'])}"
    assert f"{unit}.{name} = {{{', '.join(values)}}};" in text
    assert all(v == 0.0 for k, v in spec["inputs"].items() if k != target)


def example_arm(session: Any, model: str) -> ArmParams:
    """The ArmParams of the example's section, as rumoca reads its parameters."""
    params = load(session, f"ContinuumArm.Examples.{model}").parameters
    changes: dict[str, Any] = {}
    for row in ARM_PARAM_ROWS:
        value = params[f"arm.{row.name}"].value
        if row.count > 1 or value is None:  # rumoca gives no array values: left at the default
            continue
        convert: dict[str, Callable[[float], Any]] = {
            "boolean": bool, "integer": int, "enumeration": lambda v: int(v) - 1}
        changes[row.name] = convert.get(row.kind, float)(value)
    return ArmParams().with_(**changes)


def scene_result(name: str, stop: float) -> Any:
    if not paths.have_fmus():
        pytest.fail("build the FMUs first: bash scripts/build.sh")
    return run_scene(dataclasses.replace(load_scene(paths.scene_file(name)), stop_time=stop))


def integrate(rhs: Any, z0: np.ndarray, t_step: float, times: np.ndarray) -> np.ndarray:
    """Radau in two pieces (before and from the step input, so that no step straddles it)."""
    before = solve_ivp(rhs, (0.0, t_step), z0, args=(False,), method="Radau", rtol=1e-9,
                       atol=1e-12, dense_output=True)
    after = solve_ivp(rhs, (t_step, times[-1]), before.y[:, -1], args=(True,), method="Radau",
                      rtol=1e-9, atol=1e-12, dense_output=True)
    return np.array([(before if t < t_step else after).sol(t) for t in times])


def test_fig5_section_equations_give_the_fmu_scene(session: Any) -> None:
    """Section's equations (der(l) = ldot, der(ldot) = qddot, the C core) with Fig5Water's
    parameters, integrated by Radau at rtol 1e-9: what a Modelica tool computes with a tight
    tolerance. The FMU's CVODE runs at rtol 1e-6: 1.1e-8 m apart where measured."""
    arm = core.Arm(example_arm(session, "Fig5Water"))
    res = scene_result("fig5_water", 0.5)
    tau = np.array([25.0, 0.0, 0.0])

    def rhs(t: float, z: np.ndarray, stepped: bool) -> np.ndarray:
        return np.concatenate([z[3:], arm.qddot(z[:3], z[3:], tau * stepped)])
    z = integrate(rhs, np.zeros(6), 0.2, res.time)
    for i in range(3):
        assert np.abs(z[:, i] - res.column(f"arm.l[{i + 1}]")).max() < 1e-7
    assert res.column("arm.l[1]")[-1] > 0.02  # the step moved the arm


def test_fig7_continuous_loop_gives_the_sampled_scene(session: Any) -> None:
    """Fig7's continuous loop (JointPID with Fig7's T_f = 1e-5 s on the section) against the
    scene's sampled loop (communication step 1e-5 s): 1.9e-6 m apart where measured (with
    T_f = 1e-4 s 1.7e-5 m); 5e-6 m is 0.016 % of the 0.031 m step."""
    arm = core.Arm(example_arm(session, "Fig7"))
    pid = load(session, "ContinuumArm.Examples.Fig7").parameters
    kp, ki, kd, u_min, u_max, t_f = (pid[f"pid.{n}"].value for n in
                                     ("Kp", "Ki", "Kd", "u_min", "u_max", "T_f"))
    assert t_f == 1e-5
    res = scene_result("fig7", 0.3)
    r1 = np.array([0.031, 0.0, 0.0])

    def rhs(t: float, z: np.ndarray, stepped: bool) -> np.ndarray:
        l, ldot, x, integral = z[:3], z[3:6], z[6:9], z[9:]
        e = r1 * stepped - l
        u_raw = kp * e + ki * integral + kd / t_f * (e - x)
        windup = ((u_raw > u_max) & (ki * e > 0)) | ((u_raw < u_min) & (ki * e < 0))
        u = np.clip(u_raw, u_min, u_max)
        return np.concatenate([ldot, arm.qddot(l, ldot, u), (e - x) / t_f,
                               np.where(windup, 0.0, e)])
    z = integrate(rhs, np.zeros(12), 0.2, res.time)
    for i in range(3):
        assert np.abs(z[:, i] - res.column(f"arm.l[{i + 1}]")).max() < 5e-6
    assert res.column("pid.u[1]").max() == 50.0  # the loop saturated
