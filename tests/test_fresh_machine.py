"""The set-up's probes test for what they install: a probe that something else satisfies lets
a developer's machine pass where a fresh one fails (docs/testing.md).

libclang is the case that happened: `libclang*.so*` matched `libclang-cpp.so.14` (the C++ API,
a dependency of clang-format), so setup.sh skipped libclang1-14 and bindgen found no libclang."""
from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FIND_LIBCLANG = ROOT / "scripts" / "find_libclang.sh"


def find_libclang(root: Path | None = None) -> subprocess.CompletedProcess[str]:
    args = ["bash", str(FIND_LIBCLANG)] + ([str(root)] if root is not None else [])
    return subprocess.run(args, capture_output=True, text=True, timeout=30)


def touch(root: Path, relative: str) -> None:
    path = root / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"")


def test_libclang_probe_is_not_satisfied_by_libclang_cpp(tmp_path: Path) -> None:
    touch(tmp_path, "usr/lib/llvm-14/lib/libclang-cpp.so.14")
    touch(tmp_path, "usr/lib/x86_64-linux-gnu/libclang-cpp.so.14")
    assert find_libclang(tmp_path).returncode == 1


@pytest.mark.parametrize("library", ["usr/lib/llvm-14/lib/libclang.so.1",
                                     "usr/lib/llvm-16/lib/libclang-16.so.16",
                                     "usr/lib/x86_64-linux-gnu/libclang-14.so.1"])
def test_libclang_probe_finds_each_name_bindgen_loads(tmp_path: Path, library: str) -> None:
    touch(tmp_path, "usr/lib/llvm-14/lib/libclang-cpp.so.14")
    touch(tmp_path, library)
    r = find_libclang(tmp_path)
    assert r.returncode == 0
    assert r.stdout.strip() == str((tmp_path / library).parent)


def test_setup_and_the_rust_check_use_the_one_probe() -> None:
    """The install condition (setup.sh) and the library the check hands to bindgen
    (check_rust_fmi.sh) are one script, so they cannot disagree again."""
    for script in ("setup.sh", "check_rust_fmi.sh"):
        text = (ROOT / "scripts" / script).read_text()
        assert "scripts/find_libclang.sh" in text, script
        assert "libclang*.so" not in text, script


@pytest.mark.skipif(shutil.which("cargo") is None,
                    reason="no cargo on this machine: setup.sh installs libclang only where cargo is")
def test_where_cargo_is_the_probe_finds_a_libclang_that_loads() -> None:
    """The same condition as the install step: with cargo present, setup.sh has installed
    libclang, and what the probe finds is a library with libclang's C API."""
    r = find_libclang()
    assert r.returncode == 0, "cargo is here but no libclang: scripts/setup.sh should have installed it"
    directory = Path(r.stdout.strip())
    candidates = sorted(p for p in directory.iterdir()
                        if p.name.startswith("libclang") and not p.name.startswith("libclang-cpp")
                        and ".so" in p.name)
    assert candidates, directory
    lib = ctypes.CDLL(str(candidates[0]))
    assert hasattr(lib, "clang_createIndex")
    if shutil.which("dpkg"):  # on Debian the file belongs to the package setup.sh installs
        owner = subprocess.run(["dpkg", "-S", str(candidates[0])], capture_output=True, text=True)
        if owner.returncode == 0:
            assert owner.stdout.startswith("libclang1-"), owner.stdout


def test_ci_turns_a_skip_into_a_failure(tmp_path: Path) -> None:
    """tests/conftest.py: under CI=true a skip fails unless its reason says no install can
    remove it ("hardware:", "nested run:"), so a tool setup.sh forgot shows as a failure."""
    test = tmp_path / "test_probe.py"
    test.write_text("import pytest\n"
                    "def test_missing_tool():\n    pytest.skip('no such tool here')\n"
                    "def test_cpu():\n    pytest.skip('hardware: no AVX2 on this processor')\n")
    shutil.copy(ROOT / "tests" / "conftest.py", tmp_path / "conftest.py")
    env = {k: v for k, v in os.environ.items() if k not in ("CONTARM_ASAN", "CONTARM_NESTED_PYTEST")}
    for ci, expected in (("true", "1 failed, 1 skipped"), ("", "2 skipped")):
        r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(test)],
                           cwd=tmp_path, env=dict(env, CI=ci), capture_output=True, text=True,
                           timeout=120)
        assert expected in r.stdout, (ci, r.stdout[-1500:])
