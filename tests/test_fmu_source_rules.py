"""The arm FMU's C files depend downward: the two FMI entry-point files (fmi2_arm.c for
co-simulation, fmi2_arm_me.c for model exchange) call the layers below them (outputs.c,
checks.c, state.c, vars.c, the integrator) and never each other; the solver layer
(integrator.c) names no FMU variable itself, it asks the FMU through a callback; the
solver-free FMUs take fmi2SetupExperiment, fmi2Terminate and the release from the glue."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "fmu_src"
ARM_FMU = SRC / "arm_fmu"
DEFINITION = re.compile(r"^(?!static)[A-Za-z_][\w \*]*?\b(\w+)\([^;]*$", re.M)


def defined_functions(path: Path) -> set[str]:
    """Names of the non-static functions a C file defines (a definition starts a line)."""
    return {m.group(1) for m in DEFINITION.finditer(path.read_text())
            if m.group(1) not in ("if", "for", "while", "switch", "return")}


def called(path: Path, names: set[str]) -> set[str]:
    text = path.read_text()
    return {n for n in names if re.search(rf"\b{n}\s*\(", text)}


@pytest.mark.parametrize("a,b", [("fmi2_arm.c", "fmi2_arm_me.c"), ("fmi2_arm_me.c", "fmi2_arm.c")])
def test_the_entry_point_files_do_not_call_each_other(a: str, b: str) -> None:
    theirs = defined_functions(ARM_FMU / b) - {n for n in defined_functions(ARM_FMU / b)
                                                 if n.startswith(("fmi2", "fmu_me_"))}
    assert called(ARM_FMU / a, theirs) == set()


def test_the_rule_sees_a_call_across() -> None:
    """The check can fail: the functions moved to outputs.c were called across before."""
    outputs = defined_functions(ARM_FMU / "outputs.c")
    assert {"arm_fmu_derivatives", "arm_fmu_init_mode_outputs", "arm_fmu_ready"} <= outputs
    assert "arm_fmu_derivatives" in called(ARM_FMU / "fmi2_arm.c", outputs)


def test_the_solver_layer_formats_no_variable_name() -> None:
    text = (ARM_FMU / "integrator.c").read_text()
    assert not re.search(r'"[A-Za-z_]+\[%d\]"', text), "integrator.c formats an indexed name"
    assert "ARM_FMU_NSEC" not in text
    assert "param_name(" in text


@pytest.mark.parametrize("fmu", ["pid/pid_fmu.c", "signal/signal_fmu.c"])
def test_solver_free_fmus_leave_the_experiment_to_the_glue(fmu: str) -> None:
    text = (SRC / fmu).read_text()
    for fn in ("fmi2SetupExperiment(", "fmi2Terminate(", "fmu_model_release("):
        assert fn not in text, (fmu, fn)
    glue = (SRC / "common" / "fmu_common_fmi2.c").read_text()
    assert "fmi2Status fmi2SetupExperiment(" in glue and "fmi2Status fmi2Terminate(" in glue
