"""The three-section FMU ContinuumArm3 (docs/model.md section 10) and the external tip load
F_tip of both arm FMUs, through fmpy (docs/fmu.md, "ContinuumArm3" and "External tip load").

- the interface of section 10 (arrays per section, the shared parameters as scalars);
- validation that names the element (``r[2]``, ``l_min[3] ... l_max[3]``), bad values;
- outputs against the numpy twin (contarm/model/chain_twin.py) at a set state;
- FMU states (rollback, serialisation into a new instance), reset, many instances;
- limit events at every section's own limits; per-section parameters in force;
- F_tip: the FMU's generalised force is the twin's (d p_tip/dq)^T F_tip (virtual work), and a
  hanging payload settles where the static balance G(q) = tau_e + tau_tip, solved
  independently with the twin and scipy, says.

This file also runs against the sanitizer build (tests/test_fmu_asan.py sets CONTARM_FMU and
CONTARM_FMU3 to build/asan/).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error

from contarm.model import chain_twin
from contarm.model.params import ArmParams
from support.fmu_helpers import FMU3_PATH, FMU_PATH, UNDER_ASAN, Arm, model
from support.fmu_state import all_values, patched

N = 3
NQ = 3 * N
L = [f"l[{k}]" for k in range(1, NQ + 1)]
LDOT = [f"ldot[{k}]" for k in range(1, NQ + 1)]
SHAPE = [f"{v}[{j}]" for v in ("phi", "theta", "s") for j in range(1, N + 1)]
TIP = ["p_tip[1]", "p_tip[2]", "p_tip[3]"]
OUTPUTS3 = L + LDOT + SHAPE + TIP + ["E_kin", "E_pot"]
PER_SECTION = chain_twin.PER_SECTION
FMUS = {1: FMU_PATH, 3: FMU3_PATH}


@pytest.fixture
def arm3():
    a = Arm("arm3", path=FMU3_PATH)
    yield a
    a.free()


def fails(fn, *args) -> FMICallException:
    with pytest.raises(FMICallException) as e:
        fn(*args)
    assert e.value.status == fmi2Error
    return e.value


def run(arm: Arm, n: int, h: float = 1e-3, names: list[str] = OUTPUTS3) -> np.ndarray:
    rows = []
    for _ in range(n):
        arm.step(h)
        rows.append([arm.time] + arm.reals(names))
    return np.array(rows)


# an S-curve drive: every actuator at a bias that holds the arm straight at mid-stroke, then
# one actuator of each section up (sections 1, 3) or down (section 2)
BIAS = 14.0
DRIVE = {"tau_e_1": BIAS + 8.0, "tau_e_4": BIAS - 8.0, "tau_e_7": BIAS + 8.0}


def s_curve_inputs() -> dict[str, float]:
    values = {f"tau_e_{k}": BIAS for k in range(1, NQ + 1)}
    values.update(DRIVE)
    return values


# ---------------------------------------------------------------- interface

def test_interface_is_that_of_section_10():
    md3, md1 = model(FMU3_PATH)[0], model(FMU_PATH)[0]
    v = {x.name: x for x in md3.modelVariables}
    assert md3.modelName == "ContinuumArm3" and md3.coSimulation.modelIdentifier == "ContinuumArm3"
    assert md3.guid != md1.guid
    for names, causality in ((("tau_e", NQ), ("F_tip", 3)), "input"), \
                            ((("l", NQ), ("ldot", NQ), ("phi", N), ("theta", N), ("s", N),
                              ("p_tip", 3), ("p_end", NQ)), "output"), \
                            ((("l_start", NQ), ("ldot_start", NQ)), "parameter"):
        for base, count in names:
            assert base not in v
            assert [v[f"{base}[{k}]"].causality for k in range(1, count + 1)] == [causality] * count
            assert f"{base}[{count + 1}]" not in v
    defaults = ArmParams()
    for f in PER_SECTION:  # an array per section, every element Table I
        assert f not in v
        assert [float(v[f"{f}[{j}]"].start) for j in (1, 2, 3)] == [getattr(defaults, f)] * 3
    for f in ("rho_w", "in_water", "C_n", "kinematics", "n_quad", "E_kin", "E_pot"):
        assert f in v  # shared parameters and the energies: scalars
    assert all(v[f"F_tip[{k}]"].start in ("0", "0.0", 0.0) for k in (1, 2, 3))
    # the one-section FMU keeps its scalars and gains F_tip and p_end
    v1 = {x.name for x in md1.modelVariables}
    assert {"k1", "phi", "l[3]", "F_tip[1]", "F_tip[3]", "p_end[3]"} <= v1 and "l[4]" not in v1
    assert "p_end[4]" not in v1
    # p_end (model.md section 11) in metres, appended: the value references before it unchanged
    v1x = {x.name: x for x in md1.modelVariables}
    for md, vs, count in ((md3, v, NQ), (md1, v1x, 3)):
        ends = [vs[f"p_end[{k}]"] for k in range(1, count + 1)]
        assert all(x.unit == "m" and x.type == "Real" for x in ends)
        assert min(x.valueReference for x in ends) > max(x.valueReference for x in
                                                         md.modelVariables
                                                         if not x.name.startswith("p_end"))


# ---------------------------------------------------------------- bad input

@pytest.mark.parametrize("params,text", [
    ({"r_2": -0.001}, "r[2] = -0.001: must be > 0"),
    ({"l_min_3": 0.05}, "l_min[3] = 0.05: must be < l_max[3] = 0.044"),
    ({"L0_2": 0.01, "l_min_2": -0.02}, "l_min[2] = -0.02: must be > -L0[2] = -0.01"),
    ({"k1_1": -1.0, "K_b_3": -2.0}, "k1[1] = -1: must be >= 0"),
    ({"n_quad": 2}, "n_quad = 2: must be in 4..64"),
    ({"l_start_4": -0.2}, "l_start[4] = -0.2: L0[2] + l_start[4] must be > 0 (L0[2] = 0.15)"),
])
def test_invalid_parameter_names_the_element(arm3, params, text):
    arm3.fmu.setupExperiment(startTime=0.0)
    arm3.set(**params)
    arm3.fmu.enterInitializationMode()
    fails(arm3.fmu.exitInitializationMode)
    assert text in arm3.log.text(), arm3.log.text()
    if "K_b_3" in params:  # every problem is reported, not only the first
        assert "K_b[3] = -2: must be >= 0" in arm3.log.text()


def test_non_finite_values_and_unknown_references_are_errors(arm3):
    arm3.fmu.setupExperiment(startTime=0.0)
    fails(arm3.fmu.setReal, [arm3.vr("k1[2]")], [math.nan])
    fails(arm3.fmu.setReal, [arm3.vr("F_tip[2]")], [math.inf])
    top = max(int(x.valueReference) for x in arm3.md.modelVariables)
    fails(arm3.fmu.getReal, [top + 1])


def test_shared_parameter_arrays_are_not_created():
    """A parameter of the whole arm is one variable: a section cannot disagree."""
    names = {x.name for x in model(FMU3_PATH)[0].modelVariables}
    for f in chain_twin.GLOBAL:
        if f == "g_vec":  # a vector of three, once
            assert {"g_vec[1]", "g_vec[3]"} <= names and "g_vec[4]" not in names
        else:
            assert f in names and f + "[1]" not in names, f


# ---------------------------------------------------------------- outputs and the twin

def test_outputs_follow_from_the_state(arm3):
    rng = np.random.default_rng(3)
    q = rng.uniform(0.0, 0.04, NQ)
    qdot = rng.normal(scale=0.2, size=NQ)
    params = {f"l_start_{k + 1}": q[k] for k in range(NQ)}
    params.update({f"ldot_start_{k + 1}": qdot[k] for k in range(NQ)})
    params.update(k1_2=900.0, r_3=0.008, m0_1=0.07)
    arm3.init(**params)
    out = dict(zip(OUTPUTS3, arm3.reals(OUTPUTS3)))
    ps = [ArmParams(m0=0.07), ArmParams(k1=900.0), ArmParams(r=0.008)]
    shapes = chain_twin.section_shapes(ps, q)
    for j in range(N):
        s, phi, theta = shapes[j]
        assert out[f"s[{j + 1}]"] == pytest.approx(s, rel=1e-14)
        assert out[f"phi[{j + 1}]"] == pytest.approx(phi, rel=1e-12)
        assert out[f"theta[{j + 1}]"] == pytest.approx(theta, rel=1e-12)
    assert np.allclose([out[n] for n in TIP], chain_twin.tip_position(ps, q), rtol=0, atol=1e-13)
    ends = arm3.reals([f"p_end[{k}]" for k in range(1, NQ + 1)])
    for j in range(N):                       # each section's end plate: its slice at xi = 1
        _, p_end = chain_twin.chain_pose(ps, q, j + 1, 1.0)
        assert np.abs(np.array(ends[3 * j:3 * j + 3]) - p_end).max() < 1e-13
    assert ends[-3:] == [out[n] for n in TIP]
    E_kin, E_pot = chain_twin.energy(ps, q, qdot)
    assert out["E_kin"] == pytest.approx(E_kin, rel=1e-10)
    assert out["E_pot"] == pytest.approx(E_pot, rel=1e-10, abs=1e-13)


@pytest.mark.parametrize("solver,bound", [(2, 0.0), (0, 1e-9)], ids=["RK4", "BDF"])
def test_equal_forces_keep_every_section_straight(arm3, solver, bound):
    """Exactly with RK4 (elementwise stages); with BDF to rounding (its difference-quotient
    Jacobian perturbs the actuators one by one, which breaks the symmetry by ulps)."""
    arm3.init(in_water=True, solver=solver)
    arm3.set(**{f"tau_e_{k}": BIAS for k in range(1, NQ + 1)})
    run(arm3, 100)
    assert max(arm3.reals([f"phi[{j}]" for j in (1, 2, 3)])) <= bound
    assert min(arm3.reals(L)) > 0.01


def test_s_curve_bends_sections_1_and_3_one_way_and_2_the_other(arm3):
    arm3.init(in_water=True)
    arm3.set(**s_curve_inputs())
    run(arm3, 600)
    phi = arm3.reals([f"phi[{j}]" for j in (1, 2, 3)])
    theta = arm3.reals([f"theta[{j}]" for j in (1, 2, 3)])
    assert min(phi) > 0.1
    # actuator 1 at alpha = 0 extended: bent towards theta = pi; shortened: towards theta = 0
    assert abs(abs(theta[0]) - math.pi) < 1e-9 and abs(abs(theta[2]) - math.pi) < 1e-9
    assert abs(theta[1]) < 1e-9


# ---------------------------------------------------------------- states, reset, instances

def test_rollback_and_serialised_state_continue_bit_identically(arm3):
    arm3.init(in_water=True)
    arm3.set(**s_curve_inputs())
    run(arm3, 30)
    state = arm3.fmu.getFMUstate()
    data = arm3.fmu.serializeFMUstate(state)
    t0 = arm3.time
    first = run(arm3, 40)
    arm3.fmu.setFMUstate(state)
    arm3.time = t0
    second = run(arm3, 40)
    assert np.array_equal(first, second)
    other = Arm("restored", path=FMU3_PATH)
    try:
        other.init()  # defaults, then the whole state (parameters too) from the bytes
        other.fmu.setFMUstate(other.fmu.deSerializeFMUstate(data))
        other.time = t0
        assert np.array_equal(run(other, 40), first)
    finally:
        other.free()
    arm3.fmu.freeFMUstate(state)


def test_reset_then_rerun_is_identical(arm3):
    arm3.init(in_water=True)
    arm3.set(**s_curve_inputs())
    first = run(arm3, 50)
    arm3.fmu.reset()
    arm3.init(in_water=True)
    arm3.set(**s_curve_inputs())
    assert np.array_equal(run(arm3, 50), first)


def test_many_instances_stepped_in_turn_equal_each_alone():
    params = [dict(in_water=True), dict(k1_2=900.0), dict(d_3=5.0, in_water=True),
              dict(m0_1=0.08, r_2=0.01), dict(kinematics=1)]
    alone = []
    for p in params:
        x = Arm("alone", path=FMU3_PATH).init(**p)
        x.set(**s_curve_inputs())
        alone.append(run(x, 20))
        x.free()
    arms = [Arm(f"a{i}", path=FMU3_PATH).init(**p) for i, p in enumerate(params)]
    rows: list[list[list[float]]] = [[] for _ in arms]
    try:
        for a in arms:
            a.set(**s_curve_inputs())
        for _ in range(20):
            for a, r in zip(arms, rows):
                a.step(1e-3)
                r.append([a.time] + a.reals(OUTPUTS3))
        for r, ref in zip(rows, alone):
            assert np.array_equal(np.array(r), ref)
        assert not np.array_equal(alone[0], alone[1])  # the parameters made a difference
    finally:
        for a in arms:
            a.free()


# ---------------------------------------------------------------- limits, per-section values

def test_limit_events_at_each_sections_own_limits():
    arm = Arm("limits", logging_on=True, path=FMU3_PATH)
    try:
        arm.fmu.setDebugLogging(True, ["logEvents"])
        arm.init(l_max_2=0.03)
        arm.set(tau_e_4=60.0, tau_e_1=60.0)
        run(arm, 300)
        events = arm.get("n_limit_events")
        text = arm.log.text()
        assert events >= 2
        assert "l[4] rises through l_max[2]" in text and "l[1] rises through l_max[1]" in text
        # beyond its own limit section 2's actuator meets the stiff spring at 0.03, not 0.044
        l1, l4 = arm.get("l[1]"), arm.get("l[4]")
        assert 0.03 < l4 < 0.0301 and 0.044 < l1 < 0.0441
    finally:
        arm.free()


def test_a_stiff_base_section_barely_moves(arm3):
    arm3.init(k1_1=1e6, K_b_1=1e4, in_water=True)
    arm3.set(**s_curve_inputs())
    run(arm3, 300)
    l = np.array(arm3.reals(L))
    assert np.abs(l[:3]).max() < 1e-4 and l[3:].min() > 0.01
    assert arm3.get("phi[1]") < 1e-3 < arm3.get("phi[2]")


# ---------------------------------------------------------------- F_tip

def _state_params(q: np.ndarray) -> dict[str, float]:
    return {f"l_start_{k + 1}": float(q[k]) for k in range(q.size)}


@pytest.mark.parametrize("n", [1, 3])
def test_tip_force_does_the_virtual_work_of_the_twins_tip_jacobian(n):
    """F_tip enters the FMU as tau_tip = (d p_tip/dq)^T F_tip: over a tiny first step from
    rest the FMU with F_tip moves as the FMU with tau_e + tau_tip (tau_tip from the twin's
    own tip Jacobian), and tau_tip . dq = F_tip . dp_tip (finite differences of the twin's
    tip point)."""
    rng = np.random.default_rng(n)
    q = rng.uniform(0.005, 0.04, 3 * n)
    F = np.array([0.8, -0.5, 0.3])
    ps = [ArmParams()] * n
    tau_tip = chain_twin.tip_force(ps, q, F)
    dq = rng.normal(size=3 * n) * 1e-7
    dp = chain_twin.tip_position(ps, q + dq) - chain_twin.tip_position(ps, q - dq)
    assert tau_tip @ (2 * dq) == pytest.approx(F @ dp, rel=1e-6)
    tau = rng.uniform(0, 10, 3 * n)
    ldot = []
    for loaded in (True, False):
        a = Arm("vw", path=FMUS[n])
        try:
            a.init(tolerance=1e-12, atol=1e-14, **_state_params(q))
            forces = tau if loaded else tau + tau_tip
            a.set(**{f"tau_e_{k + 1}": forces[k] for k in range(3 * n)})
            if loaded:
                a.set(F_tip_1=F[0], F_tip_2=F[1], F_tip_3=F[2])
            a.step(1e-6)
            ldot.append(np.array(a.reals([f"ldot[{k + 1}]" for k in range(3 * n)])))
        finally:
            a.free()
    # equal at t = 0; over the step tau_tip(q(t)) differs by O(h) relative
    assert np.abs(ldot[0] - ldot[1]).max() <= 1e-5 * np.abs(ldot[1]).max()
    assert np.abs(ldot[1]).max() > 1e-6


@pytest.mark.parametrize("n", [1, 3])
def test_hanging_payload_rests_at_the_static_balance(n):
    """A payload of 30 g hangs at the tip (gravity along -z, F_tip = (0, 0, -m g)) of an
    arm in water bent by constant actuator forces. The static balance G(q) = tau_e + tau_tip
    is solved independently (the twin's potential forces, buoyancy included, and its tip
    Jacobian; scipy's root finder): started there the FMU stays there, and from the straight
    arm at rest it settles there (the bending modes decay slowly: a long run, one section)."""
    from scipy.optimize import root
    m, g = 0.03, 9.81
    F = np.array([0.0, 0.0, -m * g])
    tau = np.tile([16.0, 11.0, 9.0], n)
    ps = [ArmParams(in_water=True)] * n
    zero = np.zeros(3 * n)

    def balance(q: np.ndarray, load: np.ndarray | None = F) -> np.ndarray:
        return chain_twin.generalized_force(ps, q, zero, tau, load)
    q_eq = root(balance, tau / 700.0, tol=1e-13).x
    assert np.abs(balance(q_eq)).max() < 1e-10  # solved (in N)
    assert np.all((q_eq > 0) & (q_eq < 0.044))  # inside the limits: the actuators' own springs
    q_free = root(lambda q: balance(q, None), q_eq, tol=1e-13).x
    assert np.abs(q_free - q_eq).max() > 1e-4  # the payload matters
    names = [f"l[{k + 1}]" for k in range(3 * n)] + [f"ldot[{k + 1}]" for k in range(3 * n)]
    for start, t_end in ((q_eq, 1.0), (zero, 6.0 if n == 1 else 0.0)):
        if t_end == 0.0:
            continue
        a = Arm("payload", path=FMUS[n])
        try:
            a.init(tolerance=1e-11, atol=1e-13, in_water=True, **_state_params(start))
            a.set(**{f"tau_e_{k + 1}": tau[k] for k in range(3 * n)})
            a.set(F_tip_3=F[2])
            for _ in range(int(round(t_end / 0.1))):
                a.step(0.1)
            y = np.array(a.reals(names))
        finally:
            a.free()
        assert np.abs(y[3 * n:]).max() < 1e-9                 # at rest
        assert np.abs(y[:3 * n] - q_eq).max() < 1e-10, (y[:3 * n], q_eq)


# ------------------------------------------------------- accuracy (results/arm3_accuracy.md)

@pytest.mark.slow
@pytest.mark.skipif(UNDER_ASAN, reason="accuracy is checked on the release build")
def test_s_curve_scene_matches_radau_references():
    """Scene (a) over 0.3 s (the drive steps at 0.2 s): the FMU at rtol 1e-12 against the C
    core's right-hand side under scipy's Radau at rtol 1e-12, to 1e-9 m; and that right-hand
    side is the numpy twin's along the trajectory (the twin itself is too slow to integrate
    here: ``python -m contarm arm3`` does, docs/results/arm3_accuracy.md)."""
    from contarm.model import chain_twin
    from contarm.model.core import Chain
    from contarm.analysis import sections as study
    sc = study.scene(stop=0.3)
    t, Y, _ = study.reference(sc, "core")
    tf, Yf, _ = study.fmu_run(sc, rtol=1e-12, atol=1e-14)
    assert np.allclose(tf, t, atol=1e-12)
    err = np.abs(Yf[:, :NQ] - Y[:, :NQ]).max()
    print(f"S-curve 0..0.3 s: FMU rtol 1e-12 vs Radau 1e-12 (core RHS): {err:.2e} m")
    assert err < 1e-9
    assert np.abs(Y[-1, :NQ] - Y[0, :NQ]).max() > 1e-3  # the drive moved the arm
    ps, chain = study.sections(sc), Chain(study.sections(sc))
    for k in (50, 200, 230, 260, 300):
        q, qd, tau = Y[k, :NQ], Y[k, NQ:], study.tau_e(sc, t[k])
        a, b = chain.qddot(q, qd, tau), chain_twin.qddot(ps, q, qd, tau)
        assert np.abs(a - b).max() <= 1e-10 * np.abs(b).max() + 1e-12, k


@pytest.mark.parametrize("n", [1, 3])
def test_tip_force_takes_an_input_derivative(n):
    """der(F_tip) makes the load linear over the next step, as der(tau_e) does the forces:
    a ramp from 0 acts as half the final force on the step's mean (to first order), and the
    derivative holds for one step only; der() of an output is an error."""
    ends = []
    for der in (None, -40.0, "mid"):
        a = Arm("der", path=FMUS[n])
        try:
            a.init(tolerance=1e-12, atol=1e-14, in_water=True,
                   **_state_params(np.full(3 * n, 0.02)))
            if der == "mid":
                a.set(F_tip_3=-40.0 * 0.5e-2)           # the ramp's mean, held
            elif der is not None:
                a.fmu.setRealInputDerivatives([a.vr("F_tip[3]")], [1], [der])
            a.step(1e-2)
            ends.append(a.reals([f"l[{k + 1}]" for k in range(3 * n)]))
            if der == -40.0:
                fails(a.fmu.setRealInputDerivatives, [a.vr("l[1]")], [1], [1.0])
        finally:
            a.free()
    none, ramp, mid = (np.array(e) for e in ends)
    assert np.abs(ramp - none).max() > 1e-7                    # the ramp acted
    assert np.abs(ramp - mid).max() < 0.5 * np.abs(mid - none).max()


BAD_STATES3 = [  # field of the serialised state, value, index, what the log names
    ("v", -1.0, "r[2]", "r[2]"),
    ("v", 0.05, "l_min[3]", "l_min[3]"),
    ("v", math.nan, "tau_e[8]", "tau_e[8]"),
    ("v", math.inf, "F_tip[1]", "F_tip[1]"),
    ("y", -1.0, 4, "L0[2]"),            # l[5] = -1 m: L0[2] + l[5] < 0
    ("y", math.nan, NQ + 7, "ldot[8]"),
    ("dtau_next", math.inf, NQ + 1, "der(F_tip[2])"),
    ("tau", math.nan, NQ + 2, "F_tip[3]"),
]


@pytest.mark.parametrize("field,value,index,named", BAD_STATES3,
                         ids=[f"{f}[{i}]={v}" for f, v, i, _ in BAD_STATES3])
def test_bad_restored_state_is_an_error_and_changes_nothing(arm3, field, value, index, named):
    """As tests/test_fmu_hardening.py does for ContinuumArm: a corrupted state is refused,
    naming the element, and the instance is as it was."""
    from contarm.cosim.fmu import FMU
    from test_fmu_hardening import _corrupted
    arm3.init(in_water=True)
    arm3.set(**s_curve_inputs())
    run(arm3, 20)
    good = arm3.fmu.getFMUstate()
    data = bytes(arm3.fmu.serializeFMUstate(good))
    bad = _corrupted(arm3, data, patched(data, arm3, field, value, index, nq=NQ))
    t0 = arm3.time
    ahead = run(arm3, 10)
    before = all_values(arm3)
    n_log = len(arm3.log.records)
    assert FMU.call(arm3.fmu.setFMUstate, bad) == fmi2Error
    assert all_values(arm3) == before
    text = "\n".join(m for _, _, m in arm3.log.records[n_log:])
    assert "fmi2SetFMUstate" in text and named in text, text
    arm3.fmu.setFMUstate(good)
    arm3.time = t0
    assert np.array_equal(run(arm3, 10), ahead)
    arm3.fmu.freeFMUstate(bad)
    arm3.fmu.freeFMUstate(good)
