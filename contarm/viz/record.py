"""What a picture of the arm needs from a run, and its record beside the CSV (``arm.json``).

A scene's arm is the unit whose FMU has the outputs ``l[1..3N]`` and ``p_tip``. The shape is
drawn from every ``l`` of it, so ``with_shape_record`` adds the missing ``l[k]`` (and the
references of the joint controllers connected to them, and a tip target ``p_ref`` where one
is set) to the recorded variables; ``write_arm_json`` stores the arm's per-section
parameters (the kinematics as the scene ran) and those column names. No plotting imports.
"""
from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path
from typing import Any

from ..atomic import write_text_atomic
from ..cosim.scene import Scene, UnitSpec
from ..model.params import ArmParams

ARM_JSON = "arm.json"
_FIELDS = {f.name for f in dataclasses.fields(ArmParams)}


def _n_sections(fmu: Path) -> int | None:
    """N of an arm FMU (3N outputs l[k] and an output p_tip), else None."""
    from fmpy import read_model_description

    try:
        md = read_model_description(str(fmu))
    except Exception:                                      # not an FMU we can read
        return None
    outs = {v.name for v in md.modelVariables if v.causality == "output"}
    if "p_tip[1]" not in outs:
        return None
    nq = sum(1 for name in outs if re.fullmatch(r"l\[\d+\]", name))
    return nq // 3 if nq and nq % 3 == 0 else None


def arm_unit(scene: Scene) -> tuple[UnitSpec, int] | None:
    """The scene's arm unit and its number of sections (None: the scene has no arm)."""
    for u in scene.units:
        if u.fmu is not None and u.fmu.exists():
            n = _n_sections(u.fmu)
            if n:
                return u, n
    return None


def sections(unit: UnitSpec, n: int) -> list[ArmParams]:
    """Each section's parameters from the unit's FMU parameters ('k1[2]' is section 2's,
    'in_water' or 'g_vec[3]' every section's; start values and solver settings are not
    the model's)."""
    per: list[dict[str, Any]] = [{} for _ in range(n)]
    g = list(ArmParams().g_vec)
    for key, value in unit.parameters.items():
        base, _, idx = key.partition("[")
        if base not in _FIELDS:
            continue
        if base == "g_vec":
            g[int(idx[:-1]) - 1] = float(value)
        elif idx:
            per[int(idx[:-1]) - 1][base] = value
        else:
            for d in per:
                d[base] = value
    return [ArmParams(**{**d, "g_vec": tuple(g)}) for d in per]


def length_columns(unit: str, n: int) -> list[str]:
    return [f"{unit}.l[{k}]" for k in range(1, 3 * n + 1)]


def reference_columns(scene: Scene, unit: str, n: int) -> list[str] | None:
    """The reference of every l[k] (the r[i] of the controller whose y[i] it feeds), or None
    where some l has none."""
    refs = []
    for col in length_columns(unit, n):
        dest = [d for d, s in scene.connections.items() if s == col and ".y[" in d]
        if not dest:
            return None
        refs.append(dest[0].replace(".y[", ".r["))
    return refs


def tip_target_columns(scene: Scene) -> list[str] | None:
    """A unit's p_ref[1..3] (a tip target), where the scene sets or connects one."""
    names = set(scene.inputs) | set(scene.connections)
    for name in sorted(names):
        if name.endswith(".p_ref[1]"):
            head = name[: -len("[1]")]
            return [f"{head}[{k}]" for k in (1, 2, 3)]
    return None


def shape_columns(scene: Scene) -> dict[str, Any] | None:
    """The record of the arm for pictures: unit, n, its length, reference and target columns."""
    found = arm_unit(scene)
    if found is None:
        return None
    unit, n = found
    return {"unit": unit.name, "n": n, "l": length_columns(unit.name, n),
            "l_ref": reference_columns(scene, unit.name, n), "p_ref": tip_target_columns(scene),
            "p_tip": [f"{unit.name}.p_tip[{k}]" for k in (1, 2, 3)]}


def with_shape_record(scene: Scene) -> Scene:
    """The scene recording also what its arm's shape needs (every l, the references)."""
    cols = shape_columns(scene)
    if cols is None:
        return scene
    extra = list(cols["l"]) + list(cols["l_ref"] or []) + list(cols["p_ref"] or [])
    extra += cols["p_tip"]
    record = list(scene.record) + [c for c in extra if c not in scene.record]
    return dataclasses.replace(scene, record=tuple(dict.fromkeys(record)))


def write_arm_json(scene: Scene, directory: Path) -> Path | None:
    """``directory/arm.json``: the arm's unit, sections' parameters and shape columns."""
    found = arm_unit(scene)
    cols = shape_columns(scene)
    if found is None or cols is None:
        return None
    unit, n = found
    plots = [{"title": sp.title, "ylabel": sp.ylabel, "variables": list(sp.variables),
              "references": list(sp.references), "labels": list(sp.labels)}
             for sp in scene.plots if not sp.x]
    data = {"scene": scene.name, "title": scene.title, **cols, "plots": plots,
            "sections": [dataclasses.asdict(p) for p in sections(unit, n)]}
    path = directory / ARM_JSON
    return write_text_atomic(path, json.dumps(data, indent=1) + "\n")   # whole or not at all


def read_arm_json(directory: Path) -> dict[str, Any]:
    """The record write_arm_json wrote, its sections as ArmParams."""
    data: dict[str, Any] = json.loads((directory / ARM_JSON).read_text())
    fields: list[dict[str, Any]] = [{k: tuple(v) if isinstance(v, list) else v
                                     for k, v in d.items()} for d in data["sections"]]
    data["sections"] = [ArmParams(**f) for f in fields]
    return data
