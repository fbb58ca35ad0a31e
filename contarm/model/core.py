"""ctypes binding of the C dynamics core (fmu_src/arm/arm.h, and chain.h for N sections).

Thin on purpose: it mirrors the header's structs and calls, so that tests and
benchmarks exercise exactly the code inside the FMU. The parameter struct is made
from the rows of the core's table (ARM_PARAM_ROWS); ``layout_mismatches`` compares
it with the layout the library reports. The library is built by
``scripts/build.sh`` (CMake target ``arm_core_shared``) into build/lib/.
"""
from __future__ import annotations

import ctypes as ct
from pathlib import Path
from typing import Any

import numpy as np

from .. import paths
from .params import ARM_PARAM_ROWS, ArmParams, ParamRow

MAX_QUAD = 64
MAX_MSF_ORDER = 16

_D3 = ct.c_double * 3
_D33 = (ct.c_double * 3) * 3


_CTYPES: dict[str, Any] = {"double": ct.c_double, "int": ct.c_int}


def _ctype(row: ParamRow) -> Any:
    """The ctypes type of a row's field: its C element type, an array if count > 1."""
    t = _CTYPES[row.ctype]
    return t * row.count if row.count > 1 else t


class _Params(ct.Structure):
    """arm_params: one field per row of the core's table, in table order."""
    _fields_ = [(row.name, _ctype(row)) for row in ARM_PARAM_ROWS]


class _Model(ct.Structure):
    _fields_ = [
        ("p", _Params), ("n_quad", ct.c_int),
        ("xi", ct.c_double * MAX_QUAD), ("w", ct.c_double * MAX_QUAD), ("A", _D33), ("B", _D33),
        ("n_coef", ct.c_int * 6), ("coef", (ct.c_double * (MAX_MSF_ORDER + 1)) * 6),
    ]


class _Shape(ct.Structure):
    _fields_ = [("s", ct.c_double), ("phi", ct.c_double), ("theta", ct.c_double)]


class _Terms(ct.Structure):
    _fields_ = [("M", _D33), ("C", _D33), ("Cqdot", _D3), ("G", _D3), ("F_elastic", _D3),
                ("D_qdot", _D3), ("tau_D", _D3)]


class _Energy(ct.Structure):
    _fields_ = [("E_kin", ct.c_double), ("E_pot", ct.c_double), ("P_gb", ct.c_double),
                ("P_b", ct.c_double), ("P_e", ct.c_double)]


def library_path() -> Path:
    """The shared core library: $CONTARM_CORE_LIB, else build/lib/libarm_core.so."""
    return paths.core_lib(check=False)


def _load(path: Path | None = None) -> ct.CDLL:
    """The core library at path (default: library_path()), with its signatures declared."""
    path = paths.require(path or library_path(), "the C dynamics core library")
    lib = ct.CDLL(str(path))
    dp = ct.POINTER(ct.c_double)
    lib.arm_params_default.argtypes = [ct.POINTER(_Params)]
    lib.arm_params_validate.argtypes = [ct.POINTER(_Params), ct.c_char_p, ct.c_size_t]
    lib.arm_params_validate.restype = ct.c_int
    lib.arm_model_init.argtypes = [ct.POINTER(_Model), ct.POINTER(_Params), ct.c_char_p, ct.c_size_t]
    lib.arm_model_init.restype = ct.c_int
    lib.arm_shape_of.argtypes = [ct.POINTER(_Model), dp]
    lib.arm_shape_of.restype = _Shape
    lib.arm_pose.argtypes = [ct.POINTER(_Model), dp, ct.c_double, dp, dp]
    lib.arm_body_jacobian.argtypes = [ct.POINTER(_Model), dp, ct.c_double, dp]
    lib.arm_eval_terms.argtypes = [ct.POINTER(_Model), dp, dp, ct.POINTER(_Terms), dp]
    lib.arm_qddot.argtypes = [ct.POINTER(_Model), dp, dp, dp, dp]
    lib.arm_qddot.restype = ct.c_int
    lib.arm_energy_of.argtypes = [ct.POINTER(_Model), dp, dp]
    lib.arm_energy_of.restype = _Energy
    lib.arm_elastic_force.argtypes = [ct.POINTER(_Params), ct.c_double]
    lib.arm_elastic_force.restype = ct.c_double
    lib.arm_params_layout.argtypes = [ct.c_int, ct.POINTER(ct.c_size_t), ct.POINTER(ct.c_size_t)]
    lib.arm_params_layout.restype = ct.c_char_p
    if hasattr(lib, "arm_chain_init"):  # a core built before chain.h has none
        _declare_chain(lib)
    return lib


_lib: ct.CDLL | None = None


def lib() -> ct.CDLL:
    global _lib
    if _lib is None:
        _lib = _load()
    return _lib


def _to_c_params(p: ArmParams) -> _Params:
    c = _Params()
    for row in ARM_PARAM_ROWS:
        v = getattr(p, row.name)
        if row.count > 1:
            v = _ctype(row)(*v)
        elif row.kind == "boolean":
            v = int(v)
        setattr(c, row.name, v)
    return c


def _from_c_params(c: _Params) -> ArmParams:
    values: dict[str, Any] = {}
    for row in ARM_PARAM_ROWS:
        v = getattr(c, row.name)
        if row.count > 1:
            v = tuple(v)
        elif row.kind == "boolean":
            v = bool(v)
        values[row.name] = v
    return ArmParams(**values)


def default_params() -> ArmParams:
    """Table I as the C core defines it (a test checks it equals ArmParams())."""
    c = _Params()
    lib().arm_params_default(ct.byref(c))
    return _from_c_params(c)


def c_layout() -> tuple[int, list[tuple[str, int]]]:
    """(sizeof(arm_params), [(field, byte offset)...]) as the C library reports them."""
    size, offset = ct.c_size_t(), ct.c_size_t()
    out = []
    k = 0
    while (name := lib().arm_params_layout(k, ct.byref(offset), ct.byref(size))) is not None:
        out.append((name.decode(), offset.value))
        k += 1
    return size.value, out


def layout_mismatches() -> list[str]:
    """How the ctypes mirror of arm_params differs from the C struct (empty: it does not)."""
    size, fields_c = c_layout()
    problems = []
    if ct.sizeof(_Params) != size:
        problems.append(f"sizeof: ctypes {ct.sizeof(_Params)}, C {size}")
    ours = [(name, getattr(_Params, name).offset) for name, *_ in _Params._fields_]
    if ours != fields_c:
        problems.append(f"fields and offsets: ctypes {ours}, C {fields_c}")
    return problems


def validate(p: ArmParams) -> tuple[int, str]:
    """(number of invalid fields, message naming each)."""
    buf = ct.create_string_buffer(2048)
    n = lib().arm_params_validate(ct.byref(_to_c_params(p)), buf, len(buf))
    return n, buf.value.decode()


class ParameterError(ValueError):
    pass


def _vec(x: np.ndarray | list[float] | tuple[float, ...]) -> ct.Array:
    a = np.asarray(x, dtype=float)
    if a.shape != (3,):
        raise ValueError(f"expected a vector of 3, got shape {a.shape}")
    return _D3(*a)


class Arm:
    """One initialised C model: evaluations of docs/model.md's terms."""

    def __init__(self, p: ArmParams) -> None:
        self.params = p
        self._model = _Model()
        buf = ct.create_string_buffer(2048)
        n = lib().arm_model_init(ct.byref(self._model), ct.byref(_to_c_params(p)), buf, len(buf))
        if n:
            raise ParameterError(buf.value.decode())
        self._out = _D3()

    def shape(self, q) -> tuple[float, float, float]:
        s = lib().arm_shape_of(ct.byref(self._model), _vec(q))
        return s.s, s.phi, s.theta

    def pose(self, q, xi: float) -> tuple[np.ndarray, np.ndarray]:
        R = (ct.c_double * 9)()
        p = _D3()
        lib().arm_pose(ct.byref(self._model), _vec(q), xi, R, p)
        return np.array(R[:]).reshape(3, 3), np.array(p[:])

    def body_jacobian(self, q, xi: float) -> np.ndarray:
        J = (ct.c_double * 18)()
        lib().arm_body_jacobian(ct.byref(self._model), _vec(q), xi, J)
        return np.array(J[:]).reshape(6, 3)

    def terms(self, q, qdot, with_dM: bool = False) -> dict[str, np.ndarray]:
        t = _Terms()
        dM = ((ct.c_double * 27)() if with_dM else None)
        lib().arm_eval_terms(ct.byref(self._model), _vec(q), _vec(qdot), ct.byref(t),
                             ct.cast(dM, ct.POINTER(ct.c_double)) if dM is not None else None)
        out = {name: np.array(np.ctypeslib.as_array(getattr(t, name))) for name, *_ in _Terms._fields_}
        if dM is not None:
            out["dM"] = np.array(dM[:]).reshape(3, 3, 3)
        return out

    def qddot(self, q, qdot, tau_e) -> np.ndarray:
        lib().arm_qddot(ct.byref(self._model), _vec(q), _vec(qdot), _vec(tau_e), self._out)
        return np.array(self._out[:])

    def energy(self, q, qdot) -> dict[str, float]:
        e = lib().arm_energy_of(ct.byref(self._model), _vec(q), _vec(qdot))
        return {name: getattr(e, name) for name, *_ in _Energy._fields_}

    def elastic_force(self, l: float) -> float:
        return lib().arm_elastic_force(ct.byref(self._model.p), l)


# ---------------------------------------------------------------- the N-section arm (chain.h)

MAX_SECTIONS = 8
_NQ = 3 * MAX_SECTIONS
_DN = ct.c_double * _NQ
_DNN = _DN * _NQ

#: the evaluations of chain.h (arm_chain_method): "auto" picks one-section for N = 1, else
#: recursive in exact and general in msf kinematics
CHAIN_METHODS = {"auto": 0, "one_section": 1, "recursive": 2, "general": 3}


class _Chain(ct.Structure):
    _fields_ = [("n", ct.c_int), ("section", _Model * MAX_SECTIONS)]


class _ChainTerms(ct.Structure):
    _fields_ = [("nq", ct.c_int), ("M", _DNN), ("C", _DNN), ("Cqdot", _DN), ("G", _DN),
                ("F_elastic", _DN), ("D_qdot", _DN), ("tau_D", _DN), ("tau_tip", _DN)]


def _declare_chain(lib: ct.CDLL) -> None:
    dp = ct.POINTER(ct.c_double)
    chain = ct.POINTER(_Chain)
    sizes = [ct.POINTER(ct.c_size_t)] * 3
    lib.arm_chain_layout.argtypes = sizes
    lib.arm_chain_init.argtypes = [chain, ct.c_int, ct.POINTER(_Params), ct.c_char_p, ct.c_size_t]
    lib.arm_chain_init.restype = ct.c_int
    lib.arm_chain_shape.argtypes = [chain, dp, ct.c_int]
    lib.arm_chain_shape.restype = _Shape
    lib.arm_chain_pose.argtypes = [chain, dp, ct.c_int, ct.c_double, dp, dp]
    lib.arm_chain_tip_pose.argtypes = [chain, dp, dp, dp]
    lib.arm_chain_body_jacobian.argtypes = [chain, dp, ct.c_int, ct.c_double, dp]
    lib.arm_chain_tip_jacobian.argtypes = [chain, dp, dp]
    lib.arm_chain_qddot_by.argtypes = [chain, ct.c_int, dp, dp, dp, dp, dp]
    lib.arm_chain_qddot_by.restype = ct.c_int
    lib.arm_chain_eval_terms_by.argtypes = [chain, ct.c_int, dp, dp, dp, ct.POINTER(_ChainTerms), dp]
    lib.arm_chain_eval_terms_by.restype = ct.c_int
    lib.arm_chain_energy_by.argtypes = [chain, ct.c_int, dp, dp, ct.POINTER(_Energy)]
    lib.arm_chain_energy_by.restype = ct.c_int


def chain_layout_mismatches() -> list[str]:
    """How the ctypes mirrors of arm_chain, arm_model, arm_chain_terms differ in size from C."""
    c_sizes = [ct.c_size_t() for _ in range(3)]
    lib().arm_chain_layout(*(ct.byref(s) for s in c_sizes))
    ours = [ct.sizeof(_Chain), ct.sizeof(_Model), ct.sizeof(_ChainTerms)]
    names = ["arm_chain", "arm_model", "arm_chain_terms"]
    return [f"sizeof({n}): ctypes {o}, C {c.value}" for n, o, c in zip(names, ours, c_sizes)
            if o != c.value]


class Chain:
    """An initialised C chain of N sections (docs/model.md section 10); sections are numbered
    j = 1..N here, as in the spec (chain.h counts from 0). ``method`` names one of
    CHAIN_METHODS."""

    def __init__(self, sections: list[ArmParams] | tuple[ArmParams, ...]) -> None:
        self.sections = tuple(sections)
        self.n = len(self.sections)
        self.nq = 3 * self.n
        self._chain = _Chain()
        params = (_Params * max(self.n, 1))(*[_to_c_params(p) for p in self.sections])
        buf = ct.create_string_buffer(8192)
        if lib().arm_chain_init(ct.byref(self._chain), self.n, params, buf, len(buf)):
            raise ParameterError(buf.value.decode())

    def _vec(self, x: Any, name: str = "q") -> ct.Array:
        a = np.asarray(x, dtype=float)
        if a.shape != (self.nq,):
            raise ValueError(f"{name} has shape {a.shape}: expected ({self.nq},)")
        return (ct.c_double * self.nq)(*a)

    @staticmethod
    def _force(F_tip: Any) -> ct.Array | None:
        return None if F_tip is None else _vec(F_tip)

    def _section(self, j: int) -> int:
        if not 1 <= j <= self.n:
            raise ValueError(f"section j = {j}: must be in 1..{self.n}")
        return j - 1

    @staticmethod
    def _method(method: str) -> int:
        if method not in CHAIN_METHODS:
            raise ValueError(f"method {method!r}: one of {', '.join(CHAIN_METHODS)}")
        return CHAIN_METHODS[method]

    def shape(self, q: Any, j: int) -> tuple[float, float, float]:
        """(s, phi, theta) of section j in its own base frame."""
        s = lib().arm_chain_shape(ct.byref(self._chain), self._vec(q), self._section(j))
        return s.s, s.phi, s.theta

    def pose(self, q: Any, j: int, xi: float) -> tuple[np.ndarray, np.ndarray]:
        """World (R, p) of the slice at xi of section j."""
        R, p = (ct.c_double * 9)(), _D3()
        lib().arm_chain_pose(ct.byref(self._chain), self._vec(q), self._section(j), xi, R, p)
        return np.array(R[:]).reshape(3, 3), np.array(p[:])

    def poses(self, q: Any, j: int, xis: Any) -> tuple[np.ndarray, np.ndarray]:
        """World (R, p) of the slices at every xi of ``xis`` of section j: (P, 3, 3), (P, 3)
        (one arm_chain_pose call each, the buffers made once)."""
        xs = np.asarray(xis, dtype=float).ravel()
        R, p = (ct.c_double * 9)(), _D3()
        qc, k = self._vec(q), self._section(j)
        Rs, ps = np.empty((xs.size, 3, 3)), np.empty((xs.size, 3))
        f = lib().arm_chain_pose
        for m, xi in enumerate(xs):
            f(ct.byref(self._chain), qc, k, float(xi), R, p)
            Rs[m] = np.reshape(R[:], (3, 3))
            ps[m] = p[:]
        return Rs, ps

    def tip_pose(self, q: Any) -> tuple[np.ndarray, np.ndarray]:
        R, p = (ct.c_double * 9)(), _D3()
        lib().arm_chain_tip_pose(ct.byref(self._chain), self._vec(q), R, p)
        return np.array(R[:]).reshape(3, 3), np.array(p[:])

    def body_jacobian(self, q: Any, j: int, xi: float) -> np.ndarray:
        """6 x 3N: the body twist (v, omega) of the slice at xi of section j per unit qdot."""
        J = (ct.c_double * (6 * self.nq))()
        lib().arm_chain_body_jacobian(ct.byref(self._chain), self._vec(q), self._section(j), xi, J)
        return np.array(J[:]).reshape(6, self.nq)

    def tip_jacobian(self, q: Any) -> np.ndarray:
        """d p_tip / d q, 3 x 3N."""
        J = (ct.c_double * (3 * self.nq))()
        lib().arm_chain_tip_jacobian(ct.byref(self._chain), self._vec(q), J)
        return np.array(J[:]).reshape(3, self.nq)

    def terms(self, q: Any, qdot: Any, F_tip: Any = None, with_dM: bool = False,
              method: str = "auto") -> dict[str, np.ndarray]:
        """M, C (with dM only), Cqdot, G, F_elastic, D_qdot, tau_D, tau_tip and, on request,
        dM[k] = dM/dq_k."""
        t = _ChainTerms()
        nq = self.nq
        dM = (ct.c_double * nq**3)() if with_dM else None
        status = lib().arm_chain_eval_terms_by(
            ct.byref(self._chain), self._method(method), self._vec(q), self._vec(qdot, "qdot"),
            self._force(F_tip), ct.byref(t), ct.cast(dM, ct.POINTER(ct.c_double)) if dM else None)
        if status:
            raise ValueError(f"method {method!r} does not evaluate the terms of this chain")
        out = {name: np.array(getattr(t, name))[:nq] for name, *_ in _ChainTerms._fields_[3:]}
        out["M"] = np.array(t.M)[:nq, :nq]
        out["C"] = np.array(t.C)[:nq, :nq]
        if dM is not None:
            out["dM"] = np.array(dM[:]).reshape(nq, nq, nq)
        return out

    def qddot(self, q: Any, qdot: Any, tau_e: Any, F_tip: Any = None,
              method: str = "auto") -> np.ndarray:
        out = (ct.c_double * self.nq)()
        status = lib().arm_chain_qddot_by(ct.byref(self._chain), self._method(method),
                                          self._vec(q), self._vec(qdot, "qdot"),
                                          self._vec(tau_e, "tau_e"), self._force(F_tip), out)
        if status == -2:
            raise ValueError(f"method {method!r} does not apply to this chain")
        return np.array(out[:])

    def energy(self, q: Any, qdot: Any, method: str = "auto") -> dict[str, float]:
        e = _Energy()
        if lib().arm_chain_energy_by(ct.byref(self._chain), self._method(method), self._vec(q),
                                     self._vec(qdot, "qdot"), ct.byref(e)):
            raise ValueError(f"method {method!r} does not apply to this chain")
        return {name: getattr(e, name) for name, *_ in _Energy._fields_}
