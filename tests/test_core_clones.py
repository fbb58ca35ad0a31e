"""The integrand loops are compiled twice (AVX2 and baseline x86-64, chosen at
load time): both must give bit-identical accelerations, so results do not
depend on the processor a host runs on."""
from __future__ import annotations

import ctypes as ct
from pathlib import Path

import numpy as np
import pytest

from contarm.model import core
from contarm.model.params import KINEMATICS_MSF, ArmParams
from support import build
from support.states import random_states

BASELINE = build.LIB / "libarm_core_baseline.so"


def _cpu_has_avx2_fma() -> bool:
    try:
        flags = Path("/proc/cpuinfo").read_text().split()
    except OSError:
        return False
    return "avx2" in flags and "fma" in flags


# on a processor without AVX2 and FMA both loads run the baseline clone: nothing to compare
pytestmark = pytest.mark.skipif(not _cpu_has_avx2_fma(),
                                reason="hardware: no AVX2/FMA on this processor, both loads "
                                       "would run the baseline clone")


def qddots(lib: ct.CDLL, p: ArmParams, states) -> np.ndarray:
    model = core._Model()
    assert lib.arm_model_init(ct.byref(model), ct.byref(core._to_c_params(p)), None, 0) == 0
    out = []
    for q, qdot in states:
        a = core._D3()
        lib.arm_qddot(ct.byref(model), core._D3(*q), core._D3(*qdot), core._D3(25.0, 0.0, 5.0), a)
        out.append(a[:])
    return np.array(out)


def test_avx2_and_baseline_builds_agree_bit_for_bit():
    assert BASELINE.exists(), f"{BASELINE} missing: run `bash scripts/build.sh`"
    clones, baseline = core._load(), core._load(BASELINE)
    for p in (ArmParams(in_water=True), ArmParams(in_water=True, kinematics=KINEMATICS_MSF)):
        states = random_states(200, seed=21, p=p)
        a, b = qddots(clones, p, states), qddots(baseline, p, states)
        assert np.all(np.isfinite(a))
        assert np.array_equal(a, b)


def chain_qddots(lib: ct.CDLL, ps: list[ArmParams], states) -> np.ndarray:
    chain = core._Chain()
    params = (core._Params * len(ps))(*[core._to_c_params(p) for p in ps])
    assert lib.arm_chain_init(ct.byref(chain), len(ps), params, None, 0) == 0
    nq = 3 * len(ps)
    vec = ct.c_double * nq
    out = []
    for q, qdot in states:
        a = vec()
        lib.arm_chain_qddot_by(ct.byref(chain), core.CHAIN_METHODS["recursive"], vec(*q), vec(*qdot),
                               vec(*np.full(nq, 10.0)), core._D3(1.0, 0.0, -2.0), a)
        out.append(a[:])
    return np.array(out)


def test_avx2_and_baseline_chains_agree_bit_for_bit():
    """The chain's cloned loops (slice kernel, slice forces, shape functions at all nodes)."""
    clones, baseline = core._load(), core._load(BASELINE)
    ps = [ArmParams(in_water=True, L0=0.15 - 0.02 * j) for j in range(3)]
    rng = np.random.default_rng(4)
    states = [(rng.uniform(-0.01, 0.05, 9), rng.normal(scale=0.3, size=9)) for _ in range(200)]
    a, b = chain_qddots(clones, ps, states), chain_qddots(baseline, ps, states)
    assert np.all(np.isfinite(a))
    assert np.array_equal(a, b)
