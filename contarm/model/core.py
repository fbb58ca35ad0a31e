"""ctypes binding of the C dynamics core (fmu_src/arm/arm.h).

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
