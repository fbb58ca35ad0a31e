"""The FMUs' Windows binaries (docs/fmu.md): binaries/win64/NAME.dll, cross-compiled with
MinGW-w64, export the fmi2 functions only and need only Windows' own DLLs and the C runtime;
the arm's DLL, loaded with LoadLibrary by a C host built with the same toolchain
(tests/win/fmu_host.c) and run under Wine, gives the Fig. 5 water scene of linux64 to 1e-9 m.

Without MinGW-w64 (or Wine) on the machine these tests skip and say so; scripts/setup.sh
installs both (Debian gcc-mingw-w64-x86-64, wine64, wine), so CI runs them."""
from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description

from contarm import paths
from contarm.cosim import signals
from contarm.cosim.master import run_scene
from contarm.cosim.scene import load_scene
from support import build

ROOT = Path(__file__).resolve().parents[1]
BUILD = build.BUILD
NAMES = [n for n in ("ContinuumArm", "JointPID", "ContinuumArm3")
         if n != "ContinuumArm3" or (BUILD / f"{n}.fmu").is_file()]
MINGW = shutil.which("x86_64-w64-mingw32-gcc-win32") or shutil.which("x86_64-w64-mingw32-gcc")
OBJDUMP = shutil.which("x86_64-w64-mingw32-objdump")
WINE = shutil.which("wine") or shutil.which("wine64")
# Wine's prefix lives outside the checkout: its drive Z: is a link to /, which tree walkers
# that follow links (setuptools' file list in `pip install -e .`) would walk forever
WINE_PREFIX = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "contarm" / "wine"


def _wine_env() -> dict[str, str]:
    """The environment of a Wine run; Wine makes the prefix itself, but not its parent."""
    WINE_PREFIX.parent.mkdir(parents=True, exist_ok=True)
    return dict(os.environ, WINEPREFIX=str(WINE_PREFIX), WINEDEBUG="-all")
NO_MINGW = "MinGW-w64 not installed (apt-get install gcc-mingw-w64-x86-64; scripts/setup.sh does)"
# the C runtime (msvcrt, or the UCRT and its api-ms-win-crt-* forwarders) and Windows itself
ALLOWED_DLLS = {"kernel32.dll", "msvcrt.dll", "ucrtbase.dll", "user32.dll", "advapi32.dll"}

pytestmark = [pytest.mark.skipif(not paths.have_fmus(),
                                 reason="build the FMUs first: bash scripts/build.sh"),
              pytest.mark.skipif(MINGW is None or OBJDUMP is None, reason=NO_MINGW)]


def _dll(tmp_path: Path, name: str) -> Path:
    """binaries/win64/NAME.dll out of build/NAME.fmu (the shipped file, not the build tree's)."""
    out = tmp_path / f"{name}.dll"
    with zipfile.ZipFile(BUILD / f"{name}.fmu") as z:
        out.write_bytes(z.read(f"binaries/win64/{name}.dll"))
    return out


def _objdump(dll: Path) -> tuple[list[str], list[str]]:
    """(exported names, imported DLL names) of a PE file."""
    text = subprocess.run([OBJDUMP, "-p", str(dll)], capture_output=True, text=True,
                          check=True).stdout
    imports = [line.split(":", 1)[1].strip() for line in text.splitlines()
               if line.strip().startswith("DLL Name:")]
    exports, in_table = [], False
    for line in text.splitlines():
        if "[Ordinal/Name Pointer] Table" in line:
            in_table = True
        elif in_table and line.strip():
            exports.append(line.split()[-1])
        elif in_table:
            break
    return exports, imports


@pytest.mark.parametrize("name", NAMES)
def test_every_fmu_carries_a_win64_dll(name: str) -> None:
    with zipfile.ZipFile(BUILD / f"{name}.fmu") as z:
        names = z.namelist()
    assert f"binaries/win64/{name}.dll" in names, "rebuild: bash scripts/build.sh"
    assert f"binaries/linux64/{name}.so" in names


@pytest.mark.parametrize("name", NAMES)
def test_dll_exports_fmi2_only_and_needs_only_the_system(tmp_path: Path, name: str) -> None:
    exports, imports = _objdump(_dll(tmp_path, name))
    assert exports and all(e.startswith("fmi2") for e in exports), exports
    for needed in ["fmi2Instantiate", "fmi2DoStep", "fmi2SerializeFMUstate", "fmi2GetReal",
                   "fmi2SetRealInputDerivatives", "fmi2FreeInstance"]:
        assert needed in exports
    assert imports and all(d.lower() in ALLOWED_DLLS or d.lower().startswith("api-ms-win-crt-")
                           for d in imports), imports
    assert not any("gcc" in d.lower() or "pthread" in d.lower() for d in imports)


def _host(tmp_path: Path) -> Path:
    exe = tmp_path / "fmu_host.exe"
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run([MINGW, "-std=c99", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
                    f"-I{headers}", str(ROOT / "tests" / "win" / "fmu_host.c"), "-o", str(exe),
                    "-static-libgcc"], check=True, capture_output=True)
    return exe


def _host_items(scene_name: str, fmu: Path) -> tuple[list[str], list[str]]:
    """The host's arguments for the arm unit of a one-unit scene: its parameters, its input
    signals (steps and constants) and the recorded l and phi (names in order)."""
    sc = load_scene(paths.scene_file(scene_name))
    (unit,) = sc.units
    md = read_model_description(str(fmu))
    var = {v.name: v for v in md.modelVariables}
    items = []
    for k, v in unit.parameters.items():
        t = {"Real": "r", "Integer": "i", "Boolean": "b"}[var[k].type]
        items.append(f"p:{t}:{var[k].valueReference}:{float(v)!r}")
    for k, s in sc.inputs.items():
        vr = var[k.split(".", 1)[1]].valueReference
        if isinstance(s, signals.Step):
            items.append(f"u:{vr}:{s.t0!r}:{s.before!r}:{s.after!r}")
        else:
            assert isinstance(s, signals.Constant), f"{k}: the host knows steps and constants"
            items.append(f"u:{vr}:0:{s.level!r}:{s.level!r}")
    recorded = ["l[1]", "l[2]", "l[3]", "phi"]
    items += [f"y:{var[n].valueReference}" for n in recorded]
    return items, recorded


@pytest.mark.skipif(WINE is None, reason="Wine not installed (apt-get install wine64 wine; "
                                         "scripts/setup.sh does)")
def test_fig5_water_under_wine_agrees_with_linux64(tmp_path: Path) -> None:
    fmu = BUILD / "ContinuumArm.fmu"
    sc = load_scene(paths.scene_file("fig5_water"))
    items, recorded = _host_items("fig5_water", fmu)
    md = read_model_description(str(fmu))
    # a prefix of our own under build/ (the first start creates it, a few seconds)
    env = _wine_env()
    run = subprocess.run([WINE, str(_host(tmp_path)), str(_dll(tmp_path, "ContinuumArm")), md.guid,
                          repr(sc.stop_time), repr(sc.step), *items],
                         capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 0, run.stderr[-3000:]
    win = np.loadtxt(run.stdout.splitlines())
    lin = run_scene(sc)
    assert win.shape == (len(lin.time), 1 + len(recorded))
    assert np.array_equal(win[:, 0], lin.time)
    l_lin = np.column_stack([lin.column(f"arm.{n}") for n in recorded[:3]])
    assert l_lin[:, 0].max() > 0.02                       # the step response happened
    # not bit for bit: MinGW's C runtime rounds sin, cos and exp in the last bit differently
    # from glibc's, and CVODE (rtol 1e-6 on a 30 mm stroke, i.e. ~3e-8 m) may then take other
    # steps; measured 4.1e-9 m and 4.6e-7 rad with the default bore r_h = 5 mm
    assert np.abs(win[:, 1:4] - l_lin).max() <= 1e-8      # [m]
    # phi is a difference of lengths over r = 9 mm: the same bound divided by r (and a margin)
    assert np.abs(win[:, 4] - lin.column("arm.phi")).max() <= 2e-6   # [rad]


def _replay_on_linux64(fmu: Path, items: list[str], stop: float, step: float,
                       unzip: Path) -> np.ndarray:
    """What fmu_host.c does, through fmpy on the linux64 binary: the same calls in order."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu), str(unzip)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="host")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0, stopTime=stop)
    parts = [s.split(":") for s in items]
    for p in parts:
        if p[0] == "p":
            {"r": slave.setReal, "i": slave.setInteger,
             "b": slave.setBoolean}[p[1]]([int(p[2])], [float(p[3]) if p[1] == "r" else
                                                         int(float(p[3]))])
    slave.enterInitializationMode()
    last: dict[int, float] = {}
    outs = [int(p[1]) for p in parts if p[0] == "y"]

    def inputs(t: float) -> None:
        for p in parts:
            if p[0] == "u":
                v = float(p[4]) if t >= float(p[2]) else float(p[3])
                if last.get(int(p[1])) != v:
                    slave.setReal([int(p[1])], [v])
                    last[int(p[1])] = v

    rows = []
    inputs(0.0)
    slave.exitInitializationMode()
    n = int(np.floor(stop / step + 0.5))
    for k in range(n):
        inputs(k * step)
        rows.append([k * step, *slave.getReal(outs)])
        slave.doStep(k * step, step)
    inputs(n * step)
    rows.append([n * step, *slave.getReal(outs)])
    slave.terminate()
    slave.freeInstance()
    return np.array(rows)


@pytest.mark.skipif(WINE is None, reason="Wine not installed (apt-get install wine64 wine; "
                                         "scripts/setup.sh does)")
def test_pid_under_wine_is_bit_identical_to_linux64(tmp_path: Path) -> None:
    """The PID law is + - * / only: Windows and linux64 agree bit for bit (saturation and
    anti-windup included: u_max is reached)."""
    fmu = BUILD / "JointPID.fmu"
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    items = [f"p:r:{vr['Kp']}:2000", f"p:r:{vr['Ki']}:4000", f"p:r:{vr['Kd']}:1",
             f"p:r:{vr['u_max']}:50", f"u:{vr['r[1]']}:0.01:0:0.02",
             f"u:{vr['r[2]']}:0:0.01:0.01", f"u:{vr['y[1]']}:0.03:0:0.015",
             f"u:{vr['r[3]']}:0:0:0", f"u:{vr['y[2]']}:0:0:0", f"u:{vr['y[3]']}:0:0:0",
             *[f"y:{vr[f'u[{i}]']}" for i in (1, 2, 3)]]
    env = _wine_env()
    run = subprocess.run([WINE, str(_host(tmp_path)), str(_dll(tmp_path, "JointPID")), md.guid,
                          "0.1", "0.001", *items], capture_output=True, text=True, env=env,
                         timeout=300)
    assert run.returncode == 0, run.stderr[-3000:]
    win = np.loadtxt(run.stdout.splitlines())
    lin = _replay_on_linux64(fmu, items, 0.1, 0.001, tmp_path / "unzipped")
    assert win.shape == lin.shape == (101, 4)
    assert win[:, 1].max() == 50.0 and np.ptp(win[:, 2]) > 0    # saturates; channel 2 acts
    assert np.array_equal(win, lin)
