"""An arm FMU's serialised state, field by field, for the tests that corrupt one field and
check that the FMU refuses it and stays as it was (tests/test_fmu_hardening.py,
tests/test_fmu_arm3.py)."""
from __future__ import annotations

import struct

from support.fmu_helpers import Arm


def layout(count: int, nq: int = 3) -> dict[str, tuple[int, str]]:
    """Offset and struct format of each field of a serialised state (the byte layout of
    fmu_src/arm_fmu/state.c, native little-endian), for `count` variables and nq actuators:
    the inputs are tau_e[1..nq] and F_tip[1..3]."""
    nu = nq + 3
    fields = [("magic", "4s"), ("version", "I"), ("bom", "I"), ("size", "I"), ("count", "I"),
              ("fmu_state", "I"), ("time", "d"), ("v", f"{count}d"), ("dtau_next", f"{nu}d"),
              ("tolerance_defined", "i"), ("tolerance", "d"), ("start_time", "d"),
              ("stop_time_defined", "i"), ("stop_time", "d"), ("t", "d"), ("y", f"{2 * nq}d"),
              ("tau", f"{nu}d"), ("dtau", f"{nu}d"), ("t_tau", "d"), ("stats", "6q")]
    out, pos = {}, 0
    for name, fmt in fields:
        out[name] = (pos, fmt)
        pos += struct.calcsize("<" + fmt)
    out["end"] = (pos, "")
    return out


def patched(data: bytes, arm: Arm, field: str, value: float, index: int | str = 0,
             nq: int = 3) -> bytes:
    """The serialised state ``data`` with element ``index`` (a number, or a variable's name for
    the field ``v``) of ``field`` set to ``value``."""
    count = struct.unpack_from("<I", data, 16)[0]
    fields = layout(count, nq)
    assert fields["end"][0] == len(data)  # the layout above is the FMU's
    pos, fmt = fields[field]
    if isinstance(index, str):  # a variable's name: its value reference is its index in v
        index = arm.vr(index)
    scalar = fmt[-1]
    pos += index * struct.calcsize("<" + scalar)
    out = bytearray(data)
    struct.pack_into("<" + scalar, out, pos, value)
    return bytes(out)


def all_values(arm: Arm) -> tuple[list[float], list[int], list[bool]]:
    """Every variable's value, by type (to compare an instance before and after)."""
    by_type: dict[str, list[int]] = {"Real": [], "Integer": [], "Boolean": []}
    for v in arm.md.modelVariables:  # an Enumeration is got as an Integer
        by_type[v.type.replace("Enumeration", "Integer")].append(int(v.valueReference))
    return (list(arm.fmu.getReal(by_type["Real"])), list(arm.fmu.getInteger(by_type["Integer"])),
            list(arm.fmu.getBoolean(by_type["Boolean"])))
