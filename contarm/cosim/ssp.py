"""A closed-loop scene as an SSP 1.0 package (``.ssp`` with ``SystemStructure.ssd``), run by
fmpy's SSP simulator.

The package holds the scene's FMUs in ``resources/``, one component per unit, every input
connected (fmpy's SSP reader wires an unconnected input to the previously looked-up source), the
scene's input signals as system input connectors, and the unit parameters as one inline
parameter set of the system ("unit.parameter" names).

fmpy's ``simulate_ssp`` steps every component with the values its input connectors got after
the previous step (outputs read after each doStep, then copied along the connections): the
master's ``delayed-jacobi`` schedule. Its result rows are taken after the step, so row k holds
the values at t_{k+1}. ``compare_with_master`` (``python -m contarm ssp SCENE``) runs both.
"""
from __future__ import annotations

import dataclasses
import sys
import zipfile
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from .master import OPTIONAL_INPUTS, MasterError, describe_fmu, run_scene
from .scene import Scene

NS = ('xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
      'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
      'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"')


def _system_input(var: str) -> str:
    """'pid.r[1]' -> 'pid_r1' (a system connector name)."""
    return var.replace(".", "_").replace("[", "").replace("]", "")


def _signals(scene: Scene) -> dict[str, Any]:
    """The scene's input signals, and a zero for every optional input that the scene leaves
    unconnected (the arm's F_tip): in the package every input is connected (fmpy's SSP
    reader would wire a loose one to the previously looked-up source)."""
    from .signals import Constant

    out: dict[str, Any] = dict(scene.inputs)
    for u in scene.units:
        if u.fmu is None:
            continue
        for name, info in describe_fmu(u.fmu)[1].items():
            full = f"{u.name}.{name}"
            if info.causality == "input" and name.split("[")[0] in OPTIONAL_INPUTS and \
                    full not in scene.inputs and full not in scene.connections:
                out[full] = Constant(0.0)
    return out


def ssd_text(scene: Scene) -> str:
    """SystemStructure.ssd of a scene whose units are all FMUs."""
    for u in scene.units:
        if u.fmu is None:
            raise MasterError(f"{scene.path}: unit '{u.name}' is not an FMU; an SSP needs FMUs")
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<ssd:SystemStructureDescription {NS} version="1.0" name={quoteattr(scene.name)}>',
             f'  <ssd:System name={quoteattr(scene.name)}>', '    <ssd:Connectors>']
    signals = _signals(scene)
    for var in signals:
        lines.append(f'      <ssd:Connector name="{_system_input(var)}" kind="input">'
                     '<ssc:Real/></ssd:Connector>')
    lines += ['    </ssd:Connectors>', '    <ssd:ParameterBindings>',
              '      <ssd:ParameterBinding>', '        <ssd:ParameterValues>',
              f'          <ssv:ParameterSet version="1.0" name="{scene.name}_parameters">',
              '            <ssv:Parameters>']
    for u in scene.units:
        for k, v in u.parameters.items():
            if isinstance(v, bool):
                if not v:
                    # fmpy's SSP simulator sets a Boolean to (value != 0.0), true for "false"
                    raise MasterError(f"{scene.path}: units.{u.name}.parameters.{k} = false "
                                      "cannot be passed through fmpy's SSP simulator; leave "
                                      "it at its default")
                val = '<ssv:Boolean value="true"/>'
            elif isinstance(v, int):
                val = f'<ssv:Integer value="{v}"/>'
            else:
                val = f'<ssv:Real value="{float(v)!r}"/>'
            lines.append(f'              <ssv:Parameter name={quoteattr(u.name + "." + k)}>'
                         f'{val}</ssv:Parameter>')
    lines += ['            </ssv:Parameters>', '          </ssv:ParameterSet>',
              '        </ssd:ParameterValues>', '      </ssd:ParameterBinding>',
              '    </ssd:ParameterBindings>', '    <ssd:Elements>']
    for u in scene.units:
        assert u.fmu is not None
        _, table = describe_fmu(u.fmu)
        lines.append(f'      <ssd:Component name={quoteattr(u.name)} '
                     f'type="application/x-fmu-sharedlibrary" '
                     f'source="resources/{u.fmu.name}">')
        lines.append('        <ssd:Connectors>')
        for name, info in table.items():
            if info.causality in ("input", "output") and info.type == "Real":
                lines.append(f'          <ssd:Connector name={quoteattr(name)} '
                             f'kind="{info.causality}"><ssc:Real/></ssd:Connector>')
        lines += ['        </ssd:Connectors>', '      </ssd:Component>']
    lines += ['    </ssd:Elements>', '    <ssd:Connections>']
    for var in signals:
        unit, name = var.split(".", 1)
        lines.append(f'      <ssd:Connection startConnector="{_system_input(var)}" '
                     f'endElement={quoteattr(unit)} endConnector={quoteattr(name)}/>')
    for dst, src in scene.connections.items():
        du, dn = dst.split(".", 1)
        su, sn = src.split(".", 1)
        lines.append(f'      <ssd:Connection startElement={quoteattr(su)} '
                     f'startConnector={quoteattr(sn)} endElement={quoteattr(du)} '
                     f'endConnector={quoteattr(dn)}/>')
    lines += ['    </ssd:Connections>', '  </ssd:System>',
              f'  <ssd:DefaultExperiment startTime="{scene.start_time!r}" '
              f'stopTime="{scene.stop_time!r}"/>', '</ssd:SystemStructureDescription>', '']
    return "\n".join(lines)


def write_ssp(scene: Scene, path: Path) -> Path:
    """The scene as an .ssp file (the FMUs copied into resources/)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd_text(scene))
        for u in scene.units:
            assert u.fmu is not None
            z.write(u.fmu, f"resources/{u.fmu.name}")
    return path


def run_ssp(scene: Scene, ssp: Path) -> dict[str, np.ndarray]:
    """Runs an .ssp with fmpy's SSP simulator at the scene's step; returns {name: column},
    "time" and the component connectors ("arm.l[1]", ...), rows after each step."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(ssp))
    pset = ssd.system.parameterBindings[0].parameterValues[0]
    signals = {_system_input(var): s.value for var, s in _signals(scene).items()}
    # fmpy advances time by repeated addition; stop half a step early so that it takes
    # exactly the scene's number of steps
    n = int(round((scene.stop_time - scene.start_time) / scene.step))
    stop = scene.start_time + (n - 0.5) * scene.step
    res: Any = simulate_ssp(str(ssp), start_time=scene.start_time, stop_time=stop,
                            step_size=scene.step, parameter_set=pset, input=signals)
    return {name: np.asarray(res[name]) for name in res.dtype.names}


def compare_with_master(scene: Scene, out: Path, quiet: bool = False) -> str:
    """Writes the scene as out/<scene>/<scene>.ssp, runs it with fmpy's SSP simulator and
    compares with the master under the same schedule (delayed Jacobi) and under its own;
    returns the Markdown table of the largest differences."""
    path = write_ssp(scene, out / scene.name / f"{scene.name}.ssp")
    if not quiet:
        print(f"  {path}: running with fmpy's SSP simulator ...", file=sys.stderr, flush=True)
    ssp = run_ssp(scene, path)
    same = run_scene(dataclasses.replace(scene, algorithm="delayed-jacobi", rollback=False,
                                         record_every=1))
    own = run_scene(dataclasses.replace(scene, record_every=1))
    lines = [f"SSP `{path.name}` ({len(ssp['time'])} steps of {scene.step:g} s) against the "
             "master:", "", "| variable | max diff, master delayed-jacobi | "
             f"max diff, master {scene.algorithm} |", "|---|---|---|"]
    for v in scene.record:
        if v in ssp and v not in scene.inputs and v not in scene.connections:  # outputs only
            a = ssp[v]
            lines.append(f"| `{v}` | {np.abs(a - same.column(v)[1:]).max():.3g} | "
                         f"{np.abs(a - own.column(v)[1:]).max():.3g} |")
    return "\n".join(lines) + "\n"
