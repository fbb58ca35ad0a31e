"""One declaration per parameter: every layer agrees with the C tables.

The tables are fmu_src/arm/arm_params_table.h (the core's parameters), fmu_src/arm_fmu/
variables.h (the arm FMU's own parameters), fmu_src/pid/pid_params_table.h (the PID's) and
fmu_src/signal/signal_params_table.h (the Signal FMU's). The build writes the Python rows from
them (contarm/*/*_params_table.py, committed); these tests check that the committed rows are
what the tables give now, and that the C struct (through the core library), the
modelDescription.xml files of ContinuumArm, ContinuumArm3 and JointPID, both documentation
pages, the Python records and the validation (the core's, the arm FMU's and JointPID's, the
Python PID's) say what the rows say: names, order, types, units, quantities, defaults, ranges
and descriptions.
"""
from __future__ import annotations

import ctypes as ct
import dataclasses
import html
import math
import re
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from typing import Any

import pytest
from fmpy.fmi1 import FMICallException

from contarm.control.pid import PID_PARAM_ROWS, PIDParams
from contarm.cosim.signal_params_table import SIGNAL_PARAM_ROWS
from contarm.model import core
from contarm.model.params import ARM_FMU_SETTING_ROWS, ARM_PARAM_ROWS, ArmParams, ParamRow
from support import build
from support.fmu_helpers import Arm
from support.pid_fmu import PIDFMU, build_pid_fmu

ROOT = Path(__file__).resolve().parents[1]
BIN = build.BIN
ARM_FMU = build.fmu("ContinuumArm")

GENERATED = [
    (BIN / "gen_model_description", ROOT / "contarm" / "model" / "arm_params_table.py"),
    (BIN / "pid_gen_md", ROOT / "contarm" / "control" / "pid_params_table.py"),
    (BIN / "signal_gen_md", ROOT / "contarm" / "cosim" / "signal_params_table.py"),
]

# The SI unit of each quantity the tables use.
QUANTITY_UNIT = {
    "Length": "m", "Mass": "kg", "Density": "kg/m3", "Acceleration": "m/s2", "Force": "N",
    "Time": "s", "Velocity": "m/s", "Angle": "rad", "Energy": "J",
    "TranslationalSpringConstant": "N/m", "RotationalSpringConstant": "N.m/rad",
    "TranslationalDampingConstant": "N.s/m", "Frequency": "Hz",
}

ALL_ROWS = (list(ARM_PARAM_ROWS) + list(ARM_FMU_SETTING_ROWS) + list(PID_PARAM_ROWS) +
            list(SIGNAL_PARAM_ROWS))


@pytest.mark.parametrize("generator,committed", GENERATED, ids=lambda x: Path(x).name)
def test_generated_python_rows_are_current(tmp_path: Path, generator: Path,
                                           committed: Path) -> None:
    fresh = tmp_path / committed.name
    subprocess.run([str(generator), "python", str(fresh)], check=True)
    assert fresh.read_bytes() == committed.read_bytes(), \
        "regenerate: cmake --build build --target update_generated"


def test_ctypes_struct_has_the_c_layout() -> None:
    size, fields_c = core.c_layout()
    assert [name for name, _ in fields_c] == [row.name for row in ARM_PARAM_ROWS]
    assert ct.sizeof(core._Params) == size
    for (name, offset), row in zip(fields_c, ARM_PARAM_ROWS):
        field = getattr(core._Params, name)
        assert field.offset == offset, name
        element = ct.sizeof(ct.c_double if row.ctype == "double" else ct.c_int)
        assert field.size == row.count * element, name
    assert core.layout_mismatches() == []


def _python_type(row: ParamRow) -> Any:
    scalar = {"real": float, "boolean": bool}.get(row.kind, int)
    return scalar if row.count == 1 else tuple


@pytest.mark.parametrize("record,rows", [(ArmParams, ARM_PARAM_ROWS), (PIDParams, PID_PARAM_ROWS)],
                         ids=["ArmParams", "PIDParams"])
def test_python_records_are_the_rows(record: Any, rows: tuple[ParamRow, ...]) -> None:
    fields = dataclasses.fields(record)
    assert [f.name for f in fields] == [row.name for row in rows]
    defaults = record()
    for row in rows:
        value = getattr(defaults, row.name)
        assert type(value) is _python_type(row), row.name
        assert value == row.default, row.name
        if row.count > 1:
            assert len(value) == row.count and all(type(x) is float for x in value), row.name


def test_c_defaults_are_the_rows() -> None:
    assert core.default_params() == ArmParams()


def test_quantities_and_units_agree() -> None:
    for row in ALL_ROWS:
        if row.quantity:
            assert QUANTITY_UNIT[row.quantity] == row.unit, row.name
        if row.kind != "real":
            assert row.unit == "" and row.quantity == "", row.name
        if row.kind == "enumeration":
            assert row.lo_inclusive and row.hi_inclusive and row.lo is not None
            assert row.hi is not None and len(row.items) == row.hi - row.lo + 1, row.name


def _model_variables(fmu: Path) -> list[ET.Element]:
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return root.find("ModelVariables").findall("ScalarVariable")


def _start(row: ParamRow, text: str | None) -> float:
    assert text is not None, row.name
    if row.kind == "boolean":
        assert text in ("true", "false")
        return float(text == "true")
    return float(text)


def _check_parameters(svs: list[ET.Element], rows: list[ParamRow]) -> None:
    """The rows' elements are one block of consecutive parameters, in table order."""
    names = [sv.get("name") for sv in svs]
    expected = [name for row in rows for name in row.element_names()]
    first = names.index(expected[0])
    assert names[first:first + len(expected)] == expected
    block = iter(svs[first:first + len(expected)])
    for row in rows:
        for default in row.defaults():
            sv = next(block)
            t = sv[0]
            assert (sv.get("causality"), sv.get("variability"), sv.get("initial")) == \
                ("parameter", "fixed", "exact"), row.name
            assert t.tag == row.fmi_type, row.name
            assert (t.get("unit") or "") == row.unit, row.name
            assert _start(row, t.get("start")) == default, row.name
            assert sv.get("description") == row.description, row.name


def _no_parameter_after(svs: list[ET.Element], last: str) -> None:
    """The table's parameters are all of them: after the last only inputs, calculated locals
    (model exchange's) and outputs appended later (the arm's p_end) follow."""
    names = [sv.get("name") for sv in svs]
    rest = svs[names.index(last) + 1:]
    assert all(sv.get("causality") in ("input", "local", "output") for sv in rest)


def test_arm_model_description_is_the_rows() -> None:
    svs = _model_variables(ARM_FMU)
    _check_parameters(svs, list(ARM_PARAM_ROWS) + list(ARM_FMU_SETTING_ROWS))
    # the settings close the parameters; the external load F_tip (inputs) follows them, then
    # model exchange's locals, then the end plates p_end (outputs)
    _no_parameter_after(svs, ARM_FMU_SETTING_ROWS[-1].element_names()[-1])
    names = [sv.get("name") for sv in svs]
    last = names.index(ARM_FMU_SETTING_ROWS[-1].element_names()[-1])
    assert names[last + 1:last + 4] == ["F_tip[1]", "F_tip[2]", "F_tip[3]"]
    assert names[-3:] == ["p_end[1]", "p_end[2]", "p_end[3]"]
    assert [sv.get("causality") for sv in svs[-3:]] == ["output"] * 3


def test_arm3_model_description_is_the_rows() -> None:
    """ContinuumArm3's parameters are the same rows: each per-section one an array of three
    (every element its default, the description saying so), the start state of nine."""
    from contarm.model.chain_twin import PER_SECTION
    n = 3

    def widened(row: ParamRow) -> ParamRow:
        if row.name in PER_SECTION:
            return dataclasses.replace(row, count=n, default=(row.default,) * n,
                                       description=row.description +
                                       " (one per section, section 1 at the base)")
        if row.name in ("l_start", "ldot_start"):
            return dataclasses.replace(row, count=3 * n, default=(0.0,) * (3 * n))
        return row
    svs = _model_variables(build.fmu("ContinuumArm3"))
    _check_parameters(svs, [widened(r) for r in list(ARM_PARAM_ROWS) +
                            list(ARM_FMU_SETTING_ROWS)])
    assert [r.name for r in ARM_PARAM_ROWS[:len(PER_SECTION)]] == list(PER_SECTION)


def test_pid_model_description_is_the_rows() -> None:
    svs = _model_variables(build_pid_fmu())
    _check_parameters(svs, list(PID_PARAM_ROWS))
    _no_parameter_after(svs, PID_PARAM_ROWS[-1].element_names()[-1])


def _doc_ranges(fmu: Path) -> dict[str, str]:
    with zipfile.ZipFile(fmu) as z:
        text = z.read("documentation/index.html").decode()
    cells = re.findall(r"<tr><td><code>([^<]*)</code></td>(?:<td>[^<]*</td>){4}<td>([^<]*)</td>",
                       text)
    return {html.unescape(name): html.unescape(cell) for name, cell in cells}


@pytest.mark.parametrize("which", ["arm", "pid"])
def test_documentation_states_each_range(which: str) -> None:
    """The C range text (documentation) and the Python mirror of it agree, for every element."""
    fmu, rows = ((ARM_FMU, list(ARM_PARAM_ROWS) + list(ARM_FMU_SETTING_ROWS)) if which == "arm"
                 else (build_pid_fmu(), list(PID_PARAM_ROWS)))
    ranges = _doc_ranges(fmu)
    for row in rows:
        for name in row.element_names():
            assert ranges[name] == row.range_text(), name


def _below(x: float, row: ParamRow) -> float:
    return x - 1 if row.kind != "real" else math.nextafter(x, -math.inf)


def _above(x: float, row: ParamRow) -> float:
    return x + 1 if row.kind != "real" else math.nextafter(x, math.inf)


def bound_cases(rows: list[ParamRow]) -> list[tuple[ParamRow, int, float, bool]]:
    """(row, element, value, accepted): just outside and just inside each bound."""
    cases = []
    for row in rows:
        for elem in range(row.count):
            if row.lo is not None:
                cases.append((row, elem, row.lo if not row.lo_inclusive else _below(row.lo, row), False))
                cases.append((row, elem, _above(row.lo, row) if not row.lo_inclusive else row.lo, True))
            if row.hi is not None:
                cases.append((row, elem, row.hi if not row.hi_inclusive else _above(row.hi, row), False))
                cases.append((row, elem, _below(row.hi, row) if not row.hi_inclusive else row.hi, True))
            if row.kind == "real":
                cases.append((row, elem, math.nan, False))
            if row.kind == "boolean":
                cases += [(row, elem, 2.0, False), (row, elem, 1.0, True), (row, elem, 0.0, True)]
    return cases


def _case_id(case: tuple[ParamRow, int, float, bool]) -> str:
    row, elem, value, ok = case
    return f"{row.element_names()[elem]}={value!r}-{'in' if ok else 'out'}"


def _record_value(row: ParamRow, default: Any, elem: int, value: float) -> Any:
    if row.count > 1:
        items = list(default)
        items[elem] = value
        return tuple(items)
    return {"real": float, "boolean": int}.get(row.kind, int)(value)


CORE_CASES = bound_cases(list(ARM_PARAM_ROWS))


@pytest.mark.parametrize("case", CORE_CASES, ids=[_case_id(c) for c in CORE_CASES])
def test_core_validation_is_the_rows(case: tuple[ParamRow, int, float, bool]) -> None:
    row, elem, value, accepted = case
    name = row.element_names()[elem]
    p = ArmParams().with_(**{row.name: _record_value(row, row.default, elem, value)})
    count, msg = core.validate(p)
    assert (row.problem(value) is None) == accepted
    if accepted:
        assert count == 0, msg
    else:
        lines = [line for line in msg.splitlines() if line.startswith(f"{name} = ")]
        assert count == 1 and len(lines) == 1, msg
        assert lines[0].split(": ", 1)[1] == row.problem(value)


SETTING_CASES = [c for c in bound_cases(list(ARM_FMU_SETTING_ROWS)) if c[0].kind != "boolean"
                 and not math.isnan(c[2])]  # fmi2SetReal refuses NaN, fmi2Boolean is 0/1


@pytest.mark.parametrize("case", SETTING_CASES, ids=[_case_id(c) for c in SETTING_CASES])
def test_arm_fmu_validation_is_the_rows(case: tuple[ParamRow, int, float, bool]) -> None:
    row, elem, value, accepted = case
    name = row.element_names()[elem]
    arm = Arm()
    try:
        if accepted:
            arm.init(**{name: value})
        else:
            with pytest.raises(FMICallException):
                arm.init(**{name: value})
            lines = [m for m in arm.log.text().splitlines() if f"invalid parameter: {name} = " in m]
            assert len(lines) == 1, arm.log.text()
            assert lines[0].endswith(f": {row.problem(value)}")
    finally:
        arm.free()


PID_CASES = [c for c in bound_cases(list(PID_PARAM_ROWS)) if c[0].kind != "boolean"]


@pytest.mark.parametrize("case", PID_CASES, ids=[_case_id(c) for c in PID_CASES])
def test_pid_validation_is_the_rows(case: tuple[ParamRow, int, float, bool]) -> None:
    row, _, value, accepted = case
    python = PIDParams(**{row.name: value}).validate()
    assert (python == []) == accepted
    if math.isnan(value):  # fmi2SetReal refuses it before the law sees it
        return
    f = PIDFMU.__new__(PIDFMU)
    try:
        if accepted:
            PIDFMU.__init__(f, build_pid_fmu(), {row.name: value})
        else:
            with pytest.raises(FMICallException):
                PIDFMU.__init__(f, build_pid_fmu(), {row.name: value})
            messages = " | ".join(m for _, m in f.messages)
            assert f"invalid parameter: {row.name} = " in messages
            assert f": {row.problem(value)}" in messages
            assert python[0].startswith(f"{row.name} = ") and python[0].endswith(
                f": {row.problem(value)}")
    finally:
        f.fmu.freeInstance()


def _types(fmu: Path) -> dict[str, ET.Element]:
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return {t.get("name"): t[0] for t in root.find("TypeDefinitions")}


def _xml_bound(text: str | None) -> float | None:
    return None if text is None else float(text)


@pytest.mark.parametrize("which", ["arm", "pid"])
def test_model_description_bounds_are_what_validation_enforces(which: str) -> None:
    """min and max of every parameter element are the bounds the validation enforces (FMI's
    are inclusive: an exclusive bound of a Real is written as itself, the value is refused and
    the next one up accepted; an Integer's exclusive bound moves by one); the selectors are
    Enumerations whose items are the row's labels; Reals with a quantity are declared through
    Modelica's type of that name and unit."""
    fmu, rows = ((ARM_FMU, list(ARM_PARAM_ROWS) + list(ARM_FMU_SETTING_ROWS)) if which == "arm"
                 else (build_pid_fmu(), list(PID_PARAM_ROWS)))
    svs = {sv.get("name"): sv[0] for sv in _model_variables(fmu)}
    types = _types(fmu)
    checked = 0
    for row in rows:
        for name in row.element_names():
            t = svs[name]
            lo, hi = _xml_bound(t.get("min")), _xml_bound(t.get("max"))
            if row.kind in ("boolean", "enumeration"):
                assert lo is None and hi is None, name
            else:
                assert (lo is None) == (row.lo is None) and (hi is None) == (row.hi is None), name
                step = 1.0 if row.kind == "integer" else 0.0
                if lo is not None:
                    assert row.lo is not None
                    assert lo == row.lo + (0.0 if row.lo_inclusive else step), name
                    assert (row.problem(lo) is None) == (row.lo_inclusive or step > 0), name
                    assert row.problem(_below(lo, row)) is not None, name
                    assert row.problem(_above(lo, row)) is None or hi == lo, name
                if hi is not None:
                    assert row.hi is not None
                    assert hi == row.hi - (0.0 if row.hi_inclusive else step), name
                    assert (row.problem(hi) is None) == (row.hi_inclusive or step > 0), name
                    assert row.problem(_above(hi, row)) is not None, name
                checked += 1
            if row.kind == "enumeration":
                assert t.tag == "Enumeration"
                items = types[t.get("declaredType")].findall("Item")
                assert [int(i.get("value")) for i in items] == \
                    list(range(int(row.lo or 0), int(row.lo or 0) + len(row.items))), name
                assert [i.get("description") or i.get("name") for i in items] == \
                    list(row.items), name
            declared = t.get("declaredType")
            if row.kind == "real" and row.quantity:
                assert declared == f"Modelica.Units.SI.{row.quantity}", name
                assert types[declared].get("quantity") == row.quantity, name
                assert types[declared].get("unit") == row.unit, name
            elif row.kind != "enumeration":
                assert declared is None, name
    assert checked > 0
