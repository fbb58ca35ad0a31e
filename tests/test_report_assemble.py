"""The report command: its help and the assembly of whatever parts exist."""
from __future__ import annotations

import json
import subprocess
import sys

from contarm.studies import report


def test_help():
    cp = subprocess.run([sys.executable, "-m", "contarm", "report", "--help"],
                        capture_output=True, text=True, timeout=60)
    assert cp.returncode == 0 and "out/report" in cp.stdout


def test_assemble(tmp_path, monkeypatch):
    monkeypatch.setattr(report, "OUT", tmp_path)
    monkeypatch.setattr(report, "REF_DIR", tmp_path / "ref")
    (tmp_path / "ref").mkdir()
    (tmp_path / "ref" / "agreement.json").write_text(json.dumps(
        {"a vs b": {"max_dl_m": 1e-13, "max_dphi_rad": 2e-11}, "wall_s": {"a": 1.0}}))
    (tmp_path / "extreme.md").write_text("# Stiff\n\n| case |\n|---|\n| x |\n")
    (tmp_path / "stability.md").write_text("# Stability\n\n![spectral radius](stability.png)\n")
    text = report.assemble()
    assert "1.000e-13" in text and "Stiff and extreme suite" in text
    assert (tmp_path / "report.md").exists()
    # published as a measured table: provenance line, figures linked into docs/figures/
    doc = report.publish(text, "python -m contarm report --fast", str(tmp_path / "results"))
    lines = open(doc).read().splitlines()
    assert lines[0] == "# Accuracy and stability report"
    assert lines[2].startswith("Measured ") and "`python -m contarm report --fast`" in lines[2]
    assert "](../figures/stability.png)" in "\n".join(lines)
    assert "](stability.png)" not in "\n".join(lines)
