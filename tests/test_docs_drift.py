"""The documentation against the checkout, so that neither can change without the other:

- the README's layout table covers every module of ``contarm/`` and every folder of
  ``fmu_src/``, and names nothing that is not there;
- the README's list of measured tables is the content of ``docs/results/``;
- the command line's help, its module docstring and the README name every verb and every
  benchmark;
- the table of contents of ``docs/fmu.md`` is its list of sections.
"""
from __future__ import annotations

import argparse
import fnmatch
import re
from pathlib import Path

import pytest

from contarm import cli

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
TICKED = re.compile(r"`([^`\n]+)`")


def section(text: str, heading: str) -> str:
    """The body of the markdown section ``heading`` (up to the next heading of its level)."""
    level = heading.split(" ", 1)[0]
    m = re.search(rf"^{re.escape(heading)}\n(.*?)(?=^{level} |\Z)", text, re.S | re.M)
    assert m, f"no section {heading!r}"
    return m.group(1)


def layout_rows() -> list[tuple[list[str], str]]:
    """(paths of the first column, the whole row) of each row of the README's layout table."""
    rows = []
    for line in section(README, "## Layout").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if not line.startswith("|") or len(cells) < 2 or cells[0] in ("path", "---"):
            continue
        rows.append((TICKED.findall(cells[0]), line))
    return rows


def covered(module: str, rows: list[tuple[list[str], str]]) -> bool:
    """A module (a path below the root) is covered by a row that names its path, by a row with
    a glob that matches it, or by the row of its folder when that row names it in backticks
    (``__init__.py`` by its folder's row alone)."""
    folder, name = module.rsplit("/", 1)
    for paths, line in rows:
        for p in paths:
            if p == module or ("*" in p and fnmatch.fnmatch(module, p)):
                return True
            if p == folder + "/" and (name == "__init__.py" or f"`{name}`" in line):
                return True
    return False


def test_the_layout_table_covers_every_python_module() -> None:
    rows = layout_rows()
    modules = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "contarm").rglob("*.py"))
    assert len(modules) > 40
    missing = [m for m in modules if not covered(m, rows)]
    assert not missing, f"modules without a row in the README's layout table: {missing}"


def test_the_layout_table_covers_every_folder_of_fmu_src() -> None:
    rows = layout_rows()
    named = {p for paths, _ in rows for p in paths}
    folders = sorted(f"fmu_src/{d.name}/" for d in (ROOT / "fmu_src").iterdir() if d.is_dir())
    assert "fmu_src/arm/" in folders
    missing = [f for f in folders if f not in named]
    assert not missing, f"folders of fmu_src/ without a row in the README's layout table: {missing}"


def test_the_layout_table_names_only_what_exists() -> None:
    """A path of the first column exists (a glob matches something); a module that a folder's
    row names in backticks is in that folder."""
    stale = []
    for paths, line in layout_rows():
        for p in paths:
            if "*" in p:
                if not list(ROOT.glob(p)):
                    stale.append(p)
            elif not (ROOT / p).exists():
                stale.append(p)
            elif p.startswith("contarm/") and p.endswith("/"):
                stale += [f"{p}{n}" for n in TICKED.findall(line)
                          if n.endswith(".py") and "/" not in n and not (ROOT / p / n).is_file()]
    assert not stale, f"the README's layout table names what is not there: {stale}"


def test_coverage_rule_rejects_an_unlisted_module() -> None:
    """The rule itself: a new module in a listed folder is not covered until its row names it."""
    rows = [(["contarm/cosim/"], "| `contarm/cosim/` | `scene.py` scene files |"),
            (["contarm/*/*_table.py"], "| `contarm/*/*_table.py` | generated |")]
    assert covered("contarm/cosim/scene.py", rows)
    assert covered("contarm/cosim/__init__.py", rows)
    assert covered("contarm/model/arm_params_table.py", rows)
    assert not covered("contarm/cosim/new_master.py", rows)
    assert not covered("contarm/viz/__init__.py", rows)


def test_the_readme_lists_every_measured_table() -> None:
    listed = set(re.findall(r"\]\(docs/results/([^)]+)\)", section(README, "## Documentation")))
    present = {p.name for p in (ROOT / "docs" / "results").iterdir() if p.is_file()}
    assert "summary.md" in present
    assert listed == present, (f"in docs/results/ but not in the README: {present - listed}; "
                               f"in the README but not in docs/results/: {listed - present}")


def test_the_readme_names_the_command_that_writes_each_table() -> None:
    """A table's header line ("Measured ... ; `command`.") and its README item name one command
    (the header may add the options it was run with)."""
    items = dict(re.findall(r"\]\(docs/results/([^)]+)\) \(`([^`]+)`", README))
    checked = 0
    for path in sorted((ROOT / "docs" / "results").glob("*.md")):
        header = re.search(r"^Measured .*; `([^`]+)`\.?$", path.read_text(), re.M)
        if header:
            said, ran = items.get(path.name, ""), header.group(1)
            assert said and (ran == said or ran.startswith(said + " -")), (path.name, said, ran)
            checked += 1
    assert checked >= 10


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    actions = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert len(actions) == 1
    return dict(actions[0].choices)


VERBS = _subcommands(cli.parser())
BENCHES = _subcommands(VERBS["bench"])


def test_the_command_line_has_the_verbs_and_benches_of_its_tables() -> None:
    assert set(cli.DELEGATED) <= set(VERBS) and {"run", "run-all", "sweep"} <= set(VERBS)
    assert set(BENCHES) == set(cli.BENCHES)


def test_the_help_lists_every_verb_and_every_bench() -> None:
    top = cli.parser().format_help()
    for verb in VERBS:
        assert re.search(rf"^\s+{re.escape(verb)}(\s|$)", top, re.M), f"--help lacks {verb}"
    bench_line = re.search(r"^\s+bench\s+(.*(?:\n\s{10,}.*)*)", top, re.M)
    assert bench_line, top
    bench_help = " ".join(bench_line.group(1).split())   # as one line, however argparse wraps
    for name in BENCHES:
        assert f"bench {name}" in bench_help, f"the help of bench lacks bench {name}"
        assert re.search(rf"^\s+{name}(\s|$)", VERBS["bench"].format_help(), re.M)


@pytest.mark.parametrize("where", ["README.md", "contarm/cli.py"])
def test_the_docs_name_every_verb_and_every_bench(where: str) -> None:
    if where == "README.md":   # the paragraph on the command line
        found = re.search(r"^The command line is .*?\n\n", README, re.S | re.M)
        assert found
        text = found.group(0)
    else:
        text = cli.__doc__ or ""
    named = set(TICKED.findall(text))
    missing = [v for v in VERBS if v != "bench" and not any(n.split()[0] == v for n in named)]
    missing += [f"bench {b}" for b in BENCHES if f"bench {b}" not in named]
    assert not missing, f"{where} does not name {missing}"


def _headings(text: str) -> list[tuple[int, str]]:
    body = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    return [(len(m.group(1)), m.group(2).strip())
            for m in re.finditer(r"^(#{2,3}) (.+)$", body, re.M)]


def _anchor(title: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", title.lower()).replace(" ", "-")


def test_the_table_of_contents_of_fmu_md_is_its_sections() -> None:
    text = (ROOT / "docs" / "fmu.md").read_text()
    toc = re.findall(r"^(\s*)- \[([^\]]+)\]\(#([^)]+)\)$", section(text, "## Contents"), re.M)
    headings = [h for h in _headings(text) if h[1] != "Contents"]
    assert len(headings) > 10
    assert [(1 + len(i) // 2 + 1, t) for i, t, _ in toc] == headings
    assert [a for _, _, a in toc] == [_anchor(t) for _, t in headings]
