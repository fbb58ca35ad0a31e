"""Rules of the core's sources that no run can show: nothing allocated, no
mutable state outside the caller's structs (so many FMU instances and
threads can share the code)."""
from __future__ import annotations

import re
from pathlib import Path

CORE = Path(__file__).resolve().parent.parent / "fmu_src" / "arm"
# with the Modelica entry points around the core: the same rules hold for them
MODELICA = CORE.parent / "modelica"
SOURCES = (sorted(CORE.glob("*.c")) + sorted(CORE.glob("*.h"))
           + sorted(MODELICA.glob("contarm_*.c")))


def code_of(path: Path) -> str:
    text = path.read_text()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def test_sources_exist():
    assert len(SOURCES) >= 10


def test_no_allocation():
    for path in SOURCES:
        assert not re.search(r"\b(malloc|calloc|realloc|free|alloca)\s*\(", code_of(path)), path.name


def test_no_mutable_static_or_global_state():
    for path in SOURCES:
        for line in code_of(path).splitlines():
            if re.match(r"\s*static\b", line) and "(" not in line.split("=")[0]:
                assert re.match(r"\s*static\s+const\b", line), f"{path.name}: {line.strip()}"
            # file-scope variables without static: a line at column 0 that declares a
            # variable (type name = ...;) outside a function
            if re.match(r"^(double|int|float|long|char|unsigned)\b[^(]*[;=]", line):
                raise AssertionError(f"{path.name}: global variable: {line.strip()}")
