"""The plan of a scene, shared by both masters: the scene checked against the units' variable
tables (``unit_tables``, ``check_scene``, before anything is instantiated), then, over
instantiated units, which value references each unit's inputs get from which signal or source,
the feedthrough order in which inputs are resolved, and what is recorded (``make_plan``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from .python_pid import pid_unit_table
from .scene import Scene, parameter_problem
from .units import OPTIONAL_INPUTS, MasterError, VarInfo, describe_fmu


@dataclass
class Wire:
    """The inputs of one unit fed from one source unit (one getReal, one setReal)."""

    src: int
    src_vrs: list[int]
    dst_vrs: list[int]
    feedthrough: bool          # some source output depends directly on the source's inputs
    idx: list[int] = field(default_factory=list)   # positions in the destination's inputs


@dataclass
class Plan:
    units: list[Any]
    input_vrs: list[list[int]]                   # per unit: all its driven inputs, in order
    signals: list[list[tuple[int, Any]]]         # per unit: (position, signal)
    wires: list[list[Wire]]                     # per unit: its incoming wires
    resolve_order: list[int]
    record_vars: list[tuple[int, int]]           # (unit index, vr)
    record_names: list[str]
    record_units: list[str]


def split_var(var: str) -> tuple[str, str]:
    unit, name = var.split(".", 1)
    return unit, name


def check_scene(scene: Scene, tables: dict[str, dict[str, VarInfo]]) -> None:
    """Check every name against the units' variable tables (before anything is instantiated)."""
    where = f"{scene.path}"

    def lookup(var: str, role: str) -> VarInfo:
        unit, name = split_var(var)
        table = tables[unit]
        if name not in table:
            raise MasterError(f"{where}: {role} '{var}': unit '{unit}' has no variable '{name}'")
        return table[name]

    for spec in scene.units:
        table = tables[spec.name]
        for k in spec.parameters:
            if k not in table:
                raise MasterError(f"{where}: units.{spec.name}.parameters.{k}: unit "
                                  f"'{spec.name}' has no variable '{k}'")
            info = table[k]
            if info.causality != "parameter":
                raise MasterError(f"{where}: units.{spec.name}.parameters.{k}: '{k}' has "
                                  f"causality '{info.causality}', expected 'parameter'")
            why = parameter_problem(spec.parameters[k], info.type)
            if why is not None:
                raise MasterError(f"{where}: units.{spec.name}.parameters.{k}: expected {why}, "
                                  f"got {spec.parameters[k]!r}")
    for dst, sig_ in scene.inputs.items():
        info = lookup(dst, "input signal")
        if info.causality != "input" or info.type != "Real":
            raise MasterError(f"{where}: input signal '{dst}': causality mismatch: '{dst}' is "
                              f"a {info.type} {info.causality}, expected a Real input")
    for dst, src in scene.connections.items():
        di = lookup(dst, "connection to")
        si = lookup(src, f"connection '{dst}' = ")
        if di.causality != "input":
            raise MasterError(f"{where}: connection '{dst}' = '{src}': causality mismatch: "
                              f"'{dst}' is {di.causality}, expected an input")
        if si.causality != "output":
            raise MasterError(f"{where}: connection '{dst}' = '{src}': causality mismatch: "
                              f"'{src}' is {si.causality}, expected an output")
        if di.type != "Real" or si.type != "Real":
            raise MasterError(f"{where}: connection '{dst}' = '{src}': only Real variables "
                              "can be connected")
        if split_var(dst)[0] == split_var(src)[0]:
            raise MasterError(f"{where}: connection '{dst}' = '{src}' connects a unit to itself")
    for spec in scene.units:
        for name, info in tables[spec.name].items():
            full = f"{spec.name}.{name}"
            if info.causality == "input" and full not in scene.inputs \
                    and full not in scene.connections \
                    and name.partition("[")[0] not in OPTIONAL_INPUTS:
                raise MasterError(f"{where}: unconnected input '{full}': give it a signal in "
                                  "[inputs] or a source in [connections]")
    for var in scene.record:
        lookup(var, "recorded variable")


def make_plan(scene: Scene, units: list[Any]) -> Plan:
    index = {u.name: i for i, u in enumerate(units)}
    input_vrs: list[list[int]] = [[] for _ in units]
    signals: list[list[tuple[int, Any]]] = [[] for _ in units]
    wires: list[list[Wire]] = [[] for _ in units]
    for dst, s in scene.inputs.items():
        un, name = split_var(dst)
        i = index[un]
        signals[i].append((len(input_vrs[i]), s))
        input_vrs[i].append(units[i].variables[name].vr)
    for dst, src in scene.connections.items():
        un, name = split_var(dst)
        sn, sname = split_var(src)
        i, j = index[un], index[sn]
        sinfo = units[j].variables[sname]
        w = next((w for w in wires[i] if w.src == j), None)
        if w is None:
            w = Wire(src=j, src_vrs=[], dst_vrs=[], feedthrough=False)
            wires[i].append(w)
        w.src_vrs.append(sinfo.vr)
        w.dst_vrs.append(units[i].variables[name].vr)
        w.feedthrough = w.feedthrough or sinfo.feedthrough
        w.idx.append(len(input_vrs[i]))
        input_vrs[i].append(units[i].variables[name].vr)
    # topological order of the feedthrough graph (Kahn; ties in scene order)
    deps = {i: {w.src for w in wires[i] if w.feedthrough} for i in range(len(units))}
    order: list[int] = []
    while len(order) < len(units):
        ready = [i for i in range(len(units)) if i not in order and deps[i] <= set(order)]
        if not ready:
            loop = [units[i].name for i in range(len(units)) if i not in order]
            raise MasterError(f"{scene.path}: algebraic loop through direct feedthrough "
                              f"between units {', '.join(loop)}")
        order.append(ready[0])
    rec_vars, rec_units = [], []
    for var in scene.record:
        un, name = split_var(var)
        info = units[index[un]].variables[name]
        rec_vars.append((index[un], info.vr))
        rec_units.append(info.unit)
    return Plan(units, input_vrs, signals, wires, order, rec_vars, list(scene.record),
                 rec_units)


def unit_tables(scene: Scene, describe: Callable[[Path], tuple[Any, dict[str, VarInfo]]]
                = describe_fmu) -> tuple[dict[str, tuple[Any, dict[str, VarInfo]]],
                                         dict[str, dict[str, VarInfo]]]:
    """(FMU unit -> (model description, variable table), every unit -> its variable table)
    of a scene; ``describe`` reads an FMU file (a sweep passes one that caches)."""
    descs: dict[str, tuple[Any, dict[str, VarInfo]]] = {}
    tables: dict[str, dict[str, VarInfo]] = {}
    for spec in scene.units:
        if spec.fmu is not None:
            descs[spec.name] = describe(spec.fmu)
            tables[spec.name] = descs[spec.name][1]
        else:
            tables[spec.name] = pid_unit_table()
    return descs, tables
