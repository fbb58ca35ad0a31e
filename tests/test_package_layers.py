"""The layers of the Python package: who may import whom (as test_core_source_rules.py checks
the C core's rules).

Every import of a ``contarm`` module, at the top of a file or inside a function, absolute or
relative, is read with ``ast`` and mapped to the layer it lands in. From the bottom:

- ``paths``, ``param_rows`` (the rows of the C parameter tables) and ``atomic`` (output
  files written whole or not at all) import nothing of the package, and every layer may
  import them;
- ``model`` (parameters, twin, C binding) and ``control`` (the PID law) only those, and not
  each other;
- ``cosim`` (FMU wrapper, scenes, master, SSP, libcosim) adds ``control`` (the Python PID
  unit); it does not know the model's Python side;
- ``viz`` (the arm's shape, its pictures, animations and viewer) adds ``model`` and
  ``cosim``;
- ``analysis`` (metrics, plots, measured tables) adds ``model``, ``cosim`` and ``viz`` (the
  shape panel of a scene figure);
- ``distributed`` (sweeps and fits on Dask) uses the library;
- ``studies`` and ``bench`` use the library and ``distributed``, never each other; ``cli``,
  ``__main__`` and ``__init__`` sit on top (``__init__`` re-exports the library only).
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "contarm"

ALLOWED: dict[str, set[str]] = {
    "paths": set(),
    "param_rows": set(),
    "atomic": set(),
    "model": {"paths", "param_rows", "atomic"},
    "control": {"paths", "param_rows", "atomic"},
    "cosim": {"paths", "param_rows", "atomic", "control"},
    "viz": {"paths", "param_rows", "atomic", "model", "control", "cosim"},
    "analysis": {"paths", "param_rows", "atomic", "model", "control", "cosim", "viz"},
    "distributed": {"paths", "param_rows", "atomic", "model", "control", "cosim", "analysis",
                    "viz"},
    "studies": {"paths", "param_rows", "atomic", "model", "control", "cosim", "analysis",
                "distributed", "viz"},
    "bench": {"paths", "param_rows", "atomic", "model", "control", "cosim", "analysis",
              "distributed", "viz"},
    "cli": {"paths", "param_rows", "atomic", "model", "control", "cosim", "analysis",
            "distributed", "studies", "bench", "viz"},
    "__main__": {"cli"},
    "__init__": {"paths", "param_rows", "atomic", "model", "control", "cosim", "analysis"},
}
LIBRARY = ("paths", "param_rows", "atomic", "model", "control", "cosim", "viz", "analysis")


def layer_of(path: Path) -> str:
    """contarm/model/twin.py -> 'model', contarm/paths.py -> 'paths'."""
    rel = path.relative_to(PACKAGE)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def _module_of(path: Path) -> list[str]:
    """contarm/cosim/fmu.py -> ['contarm', 'cosim', 'fmu'] (a package's __init__: its dir)."""
    parts = ["contarm", *path.relative_to(PACKAGE).with_suffix("").parts]
    return parts[:-1] if parts[-1] == "__init__" else parts


def imported_layers(source: str, path: Path) -> set[tuple[str, int]]:
    """(layer, line) of every contarm module that ``source`` (the file at ``path``) imports."""
    here = _module_of(path)
    package = here if path.name == "__init__.py" else here[:-1]
    found: set[tuple[str, int]] = set()

    def add(dotted: list[str], line: int) -> None:
        if dotted[:1] == ["contarm"] and len(dotted) > 1:
            found.add((dotted[1], line))

    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name.split("."), node.lineno)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                target = base + (node.module.split(".") if node.module else [])
            else:
                target = (node.module or "").split(".")
            if len(target) == 1 and target == ["contarm"]:
                for alias in node.names:      # from contarm import paths / from .. import x
                    add(["contarm", alias.name], node.lineno)
            else:
                add(target, node.lineno)
    return found


def violations(path: Path, source: str | None = None) -> list[str]:
    layer = layer_of(path)
    text = path.read_text() if source is None else source
    bad = []
    for target, line in sorted(imported_layers(text, path)):
        if target != layer and target not in ALLOWED[layer]:
            bad.append(f"{path.relative_to(PACKAGE.parent)}:{line}: layer '{layer}' imports "
                       f"'{target}' (allowed: {', '.join(sorted(ALLOWED[layer])) or 'nothing'})")
    return bad


FILES = sorted(PACKAGE.rglob("*.py"))


def test_every_file_is_in_a_known_layer() -> None:
    assert {layer_of(f) for f in FILES} == set(ALLOWED)


@pytest.mark.parametrize("path", FILES, ids=[str(f.relative_to(PACKAGE)) for f in FILES])
def test_imports_follow_the_layers(path: Path) -> None:
    assert violations(path) == []


def test_library_never_imports_studies_or_bench() -> None:
    """The library (LIBRARY) never imports what is built on it, over all its files at once."""
    for f in FILES:
        if layer_of(f) in LIBRARY:
            assert not {t for t, _ in imported_layers(f.read_text(), f)} & {
                "distributed", "studies", "bench", "cli"}, f


def test_the_checker_catches_each_kind_of_import() -> None:
    """The rules can fail: a model module that imports cosim, written every way."""
    fake = PACKAGE / "model" / "params.py"
    for line in ("from ..cosim import master", "from ..cosim.master import run_scene",
                 "import contarm.cosim.master", "from contarm.cosim import fmu",
                 "from contarm import cosim", "def f():\n    from .. import studies"):
        assert violations(fake, line + "\n"), line
    assert violations(fake, "from . import twin\nfrom .. import paths\n") == []
    init = PACKAGE / "cosim" / "__init__.py"
    assert violations(init, "from ..studies import report\n")
    assert violations(init, "from .master import run_scene\n") == []


# Inside cosim, the two masters sit side by side on the shared modules, and only the facade
# ``master`` (run_scene) knows both: a fixed-step change cannot reach the monolithic master
# through a hidden import, nor the other way round.
COSIM_MASTERS = {"fixed_step": "monolithic", "monolithic": "fixed_step"}
COSIM_SHARED = ("units", "plan", "result", "python_pid", "scene", "signals", "fmu")


def cosim_modules_imported(path: Path, source: str | None = None) -> set[str]:
    """The cosim modules that a cosim file imports (by module name, e.g. 'plan')."""
    text = path.read_text() if source is None else source
    found: set[str] = set()
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1 and node.module:
                found.add(node.module.split(".")[0])
            elif node.level == 1:
                found.update(a.name for a in node.names)
            elif node.module and node.module.startswith("contarm.cosim."):
                found.add(node.module.split(".")[2])
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("contarm.cosim."):
                    found.add(alias.name.split(".")[2])
    return found


@pytest.mark.parametrize("master", sorted(COSIM_MASTERS))
def test_neither_master_imports_the_other(master: str) -> None:
    path = PACKAGE / "cosim" / f"{master}.py"
    assert COSIM_MASTERS[master] not in cosim_modules_imported(path)
    assert "master" not in cosim_modules_imported(path)


@pytest.mark.parametrize("shared", COSIM_SHARED)
def test_shared_cosim_modules_import_no_master(shared: str) -> None:
    path = PACKAGE / "cosim" / f"{shared}.py"
    assert not cosim_modules_imported(path) & {"master", "fixed_step", "monolithic"}


def test_the_master_rule_can_fail() -> None:
    path = PACKAGE / "cosim" / "fixed_step.py"
    for line in ("from .monolithic import run_monolithic", "from . import monolithic",
                 "def f():\n    from contarm.cosim.monolithic import MEUnit"):
        assert "monolithic" in cosim_modules_imported(path, line + "\n"), line
