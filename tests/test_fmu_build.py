"""The ContinuumArm FMU as an artefact (docs/fmu.md, "Binary"): validation, exported
symbols, linked libraries, modelDescription.xml against the C variable table and
docs/model.md, documentation and licences (the rebuild from sources/ alone:
tests/test_fmu_sources.py). The three-section ContinuumArm3, made of the same sources,
passes the same artefact tests (validation, layout, symbols, libraries)."""
from __future__ import annotations

import re
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

from support import build
from support.build import ROOT

FMU = build.fmu("ContinuumArm")
CANONICAL = ROOT / "modelDescription.xml"
GENERATED = build.BUILD / "generated" / "ContinuumArm" / "modelDescription.xml"
GENERATOR = build.BIN / "gen_model_description"
FMU3 = build.fmu("ContinuumArm3")
BOTH = pytest.mark.parametrize("fmu", [FMU, FMU3], ids=lambda p: p.stem)


def _so(fmu: Path) -> Path:
    return build.BUILD / "fmu_bin" / fmu.stem / f"{fmu.stem}.so"


# docs/model.md section 9, ContinuumArm: name -> (causality, type, unit)
MODEL_MD_SECTION_9: dict[str, tuple[str, str, str | None]] = {}
for i in (1, 2, 3):
    MODEL_MD_SECTION_9[f"tau_e[{i}]"] = ("input", "Real", "N")
    MODEL_MD_SECTION_9[f"l[{i}]"] = ("output", "Real", "m")
    MODEL_MD_SECTION_9[f"ldot[{i}]"] = ("output", "Real", "m/s")
    MODEL_MD_SECTION_9[f"p_tip[{i}]"] = ("output", "Real", "m")
    MODEL_MD_SECTION_9[f"g_vec[{i}]"] = ("parameter", "Real", "m/s2")
    MODEL_MD_SECTION_9[f"l_start[{i}]"] = ("parameter", "Real", "m")
    MODEL_MD_SECTION_9[f"ldot_start[{i}]"] = ("parameter", "Real", "m/s")
MODEL_MD_SECTION_9.update({
    "phi": ("output", "Real", "rad"), "theta": ("output", "Real", "rad"),
    "s": ("output", "Real", "m"), "E_kin": ("output", "Real", "J"),
    "E_pot": ("output", "Real", "J"),
    "L0": ("parameter", "Real", "m"), "r": ("parameter", "Real", "m"),
    "l_min": ("parameter", "Real", "m"), "l_max": ("parameter", "Real", "m"),
    "m0": ("parameter", "Real", "kg"), "r_h": ("parameter", "Real", "m"),
    "k1": ("parameter", "Real", "N/m"), "k2": ("parameter", "Real", "N/m"),
    "K_b": ("parameter", "Real", "N.m/rad"), "d": ("parameter", "Real", "N.s/m"),
    "rho_w": ("parameter", "Real", "kg/m3"), "in_water": ("parameter", "Boolean", None),
    "C_n": ("parameter", "Real", None), "C_f": ("parameter", "Real", None),
    "C_top": ("parameter", "Real", None), "added_mass": ("parameter", "Boolean", None),
    "C_a": ("parameter", "Real", None), "kinematics": ("parameter", "Enumeration", None),
    "msf_order": ("parameter", "Integer", None), "limit_law": ("parameter", "Enumeration", None),
    "n_quad": ("parameter", "Integer", None),
    "solver": ("parameter", "Enumeration", None), "rtol": ("parameter", "Real", None),
    "atol": ("parameter", "Real", None), "h_max": ("parameter", "Real", "s"),
    "rk4_substeps": ("parameter", "Integer", None),
    "limit_events": ("parameter", "Boolean", None),
})

SI_BASE = {"m": {"m": 1}, "m/s": {"m": 1, "s": -1}, "m/s2": {"m": 1, "s": -2},
           "s": {"s": 1}, "rad": {"rad": 1}, "kg": {"kg": 1}, "kg/m3": {"kg": 1, "m": -3},
           "N": {"kg": 1, "m": 1, "s": -2}, "N/m": {"kg": 1, "s": -2},
           "N.s/m": {"kg": 1, "s": -1}, "N.m/rad": {"kg": 1, "m": 2, "s": -2, "rad": -1},
           "J": {"kg": 1, "m": 2, "s": -2}}


def _variables(xml_path: Path) -> dict[str, dict[str, str]]:
    root = ET.parse(xml_path).getroot()
    out = {}
    for sv in root.find("ModelVariables"):
        t = sv[0]
        out[sv.get("name")] = dict(sv.attrib, type=t.tag, **{f"t_{k}": v for k, v in t.attrib.items()})
    return out


@BOTH
def test_fmpy_validate_reports_no_problems(fmu):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(fmu)) == []
    r = subprocess.run(["fmpy", "validate", str(fmu)], capture_output=True, text=True)
    if r.returncode == 0:  # the command-line tool, where it is on PATH
        assert "No problems found" in r.stdout


@BOTH
def test_fmu_layout(fmu):
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        config = z.read("sources/arm_fmu_config.h").decode()
    n = 1 if fmu.stem == "ContinuumArm" else int(fmu.stem[len("ContinuumArm"):])
    assert f"#define ARM_FMU_NSEC {n} " in config  # the section count travels with the sources
    for required in ["modelDescription.xml", f"binaries/linux64/{fmu.stem}.so",
                     "documentation/index.html", "sources/fmi2_arm.c", "sources/arm.h"]:
        assert required in names
    assert any(n.startswith("documentation/licenses/") and not n.endswith("/") for n in names)


@BOTH
def test_only_libc_and_libm_are_linked(fmu):
    out = subprocess.run(["ldd", str(_so(fmu))], capture_output=True, text=True,
                         check=True).stdout
    libs = [line.split()[0] for line in out.strip().splitlines()]
    allowed = re.compile(r"^(linux-vdso\.so\.1|libc\.so\.6|libm\.so\.6|/lib64/ld-linux-x86-64\.so\.2)$")
    assert libs and all(allowed.match(x) for x in libs), libs


@BOTH
def test_only_fmi2_functions_are_exported(fmu):
    out = subprocess.run(["nm", "-D", "--defined-only", str(_so(fmu))], capture_output=True,
                         text=True, check=True).stdout
    syms = [line.split()[-1] for line in out.strip().splitlines()]
    assert syms and all(s.startswith("fmi2") for s in syms), [s for s in syms if not s.startswith("fmi2")]
    for needed in ["fmi2Instantiate", "fmi2DoStep", "fmi2SerializeFMUstate",
                   "fmi2SetRealInputDerivatives", "fmi2GetRealStatus"]:
        assert needed in syms


def test_canonical_model_description_equals_the_generated_one(tmp_path):
    """The top-level copy, the XML inside the FMU and the generator's output agree byte by byte."""
    fresh = tmp_path / "md.xml"
    subprocess.run([str(GENERATOR), "xml", str(fresh)], check=True)
    canonical = CANONICAL.read_bytes()
    assert fresh.read_bytes() == canonical, "regenerate: build/bin/gen_model_description xml modelDescription.xml"
    assert GENERATED.read_bytes() == canonical
    with zipfile.ZipFile(FMU) as z:
        assert z.read("modelDescription.xml") == canonical


def test_model_description_is_clean_ascii():
    text = CANONICAL.read_bytes()
    text.decode("ascii")
    assert b"\t" not in text
    assert not any(line.endswith(b" ") for line in text.splitlines())


def test_interface_names_of_model_md_section_9():
    v = _variables(CANONICAL)
    for name, (causality, typ, unit) in MODEL_MD_SECTION_9.items():
        assert name in v, name
        assert v[name]["causality"] == causality, name
        assert v[name]["type"] == typ, name
        assert v[name].get("t_unit") == unit, name
        if causality == "parameter":
            assert v[name]["variability"] == "fixed" and v[name]["initial"] == "exact"
        if causality == "output":
            assert v[name]["initial"] == "calculated" and "t_start" not in v[name]
    refs = [int(x["valueReference"]) for x in v.values()]
    assert refs == list(range(len(refs)))  # the row number of the C table


def test_start_values_are_the_parameter_record_defaults():
    from contarm.model.params import ArmParams
    v = _variables(CANONICAL)
    p = ArmParams()
    for name, value in vars(p).items():
        if name == "g_vec":
            for i, g in enumerate(value, 1):
                assert float(v[f"g_vec[{i}]"]["t_start"]) == g
        elif isinstance(value, bool):
            assert v[name]["t_start"] == ("true" if value else "false"), name
        elif isinstance(value, int):
            assert int(v[name]["t_start"]) == value, name
        else:
            assert float(v[name]["t_start"]) == value, name
    assert float(v["rtol"]["t_start"]) == 1e-6
    assert v["limit_events"]["t_start"] == "true"
    assert int(v["solver"]["t_start"]) == 0


def test_units_are_declared_in_si():
    root = ET.parse(CANONICAL).getroot()
    units = {u.get("name"): {k: int(x) for k, x in u.find("BaseUnit").attrib.items()}
             for u in root.find("UnitDefinitions")}
    for name, expect in units.items():
        assert SI_BASE[name] == expect, name
    for name, x in _variables(CANONICAL).items():
        if "t_unit" in x:
            assert x["t_unit"] in units, name


def test_model_structure():
    root = ET.parse(CANONICAL).getroot()
    names = [sv.get("name") for sv in root.find("ModelVariables")]
    outputs = [i + 1 for i, sv in enumerate(root.find("ModelVariables"))
               if sv.get("causality") == "output"]
    ms = root.find("ModelStructure")
    listed = [int(u.get("index")) for u in ms.find("Outputs")]
    assert listed == outputs
    # no feedthrough: outputs depend on the continuous states (l, ldot) only
    states = {names.index(f"{v}[{i}]") + 1 for v in ("l", "ldot") for i in (1, 2, 3)}
    for u in ms.find("Outputs"):
        deps = {int(d) for d in u.get("dependencies").split()}
        assert deps <= states, names[int(u.get("index")) - 1]
    out_deps = {int(u.get("index")): u.get("dependencies") for u in ms.find("Outputs")}
    assert out_deps[names.index("l[2]") + 1] == str(names.index("l[2]") + 1)
    init = {int(u.get("index")): u.get("dependencies") for u in ms.find("InitialUnknowns")}
    lddot = [names.index(f"lddot[{i}]") + 1 for i in (1, 2, 3)]
    assert sorted(init) == sorted(outputs + lddot)   # and model exchange's derivatives
    assert names[int(init[names.index("l[2]") + 1]) - 1] == "l_start[2]"
    assert names[int(init[names.index("ldot[3]") + 1]) - 1] == "ldot_start[3]"
    cats = [c.get("name") for c in root.find("LogCategories")]
    assert {"logEvents", "logSolver", "logCalls", "logStatusError"} <= set(cats)
    de = root.find("DefaultExperiment")
    assert float(de.get("stepSize")) == 1e-3 and float(de.get("stopTime")) == 1.0
    cs = root.find("CoSimulation").attrib
    for cap in ["canHandleVariableCommunicationStepSize", "canInterpolateInputs",
                "canGetAndSetFMUstate", "canSerializeFMUstate"]:
        assert cs[cap] == "true"


def test_documentation_lists_every_variable_and_the_licence():
    with zipfile.ZipFile(FMU) as z:
        html = z.read("documentation/index.html").decode()
        lic = [z.read(n).decode(errors="replace") for n in z.namelist()
               if n.startswith("documentation/licenses/") and not n.endswith("/")]
    for name in _variables(CANONICAL):
        assert f"<code>{name}</code>" in html, name
    assert "Where the model is valid" in html
    # the SUNDIALS licence text itself (BSD-3-Clause), taken from its source package
    assert any("Redistribution and use in source and binary forms" in t and "BSD" in t
               for t in lic)
