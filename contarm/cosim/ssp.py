"""A closed-loop scene as an SSP 1.0 package (``.ssp`` with ``SystemStructure.ssd``) that other
co-simulation tools run: fmpy's SSP simulator and ecos (``ecospy``) load it and give the same
result.

The package holds the scene's FMUs and ``Signal.fmu`` in ``resources/``, one component per unit
and one Signal component per input signal of the scene (``ref_pid_r1`` drives ``pid.r[1]``:
the forms of ``signals.py`` computed in C, ``signal_source.py``), every input connected from
another component (ecos takes a connection only between components), and the parameters bound
to each component (``ParameterBindings`` inside the component, the only ones ecos reads) in one
parameter set named ``parameters``.

Both tools step every component with the values its input connectors got after the previous
step (outputs read after each doStep, then copied along the connections): the master's
``delayed-jacobi`` schedule, and a Signal unit's output after its step to t_k is the signal at
t_k. fmpy takes the parameter set as an argument and sets a Boolean to (value != 0.0), so that
``run_fmpy`` hands it the components' sets with the Booleans as Python bools; ecos applies the
set named at initialisation. ``compare_with_master`` (``python -m contarm ssp SCENE``) runs both
tools and the master.
"""
from __future__ import annotations

import dataclasses
import sys
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from .. import paths
from .master import run_scene
from .units import OPTIONAL_INPUTS, MasterError, describe_fmu
from .scene import Scene
from .signal_source import as_signal_units

NS = ('xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
      'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
      'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"')
PARAMETER_SET = "parameters"


def _attr(value: str) -> str:
    from xml.sax.saxutils import quoteattr
    return quoteattr(value)


def _parameter(name: str, v: float | int | bool) -> str:
    if isinstance(v, bool):
        val = f'<ssv:Boolean value="{"true" if v else "false"}"/>'
    elif isinstance(v, int):
        val = f'<ssv:Integer value="{v}"/>'
    else:
        val = f'<ssv:Real value="{float(v)!r}"/>'
    return f'            <ssv:Parameter name={_attr(name)}>{val}</ssv:Parameter>'


def _loose_optional_input(system: Scene, unit: str, name: str, causality: str) -> bool:
    """An optional input (the arm's F_tip) that nothing drives gets no connector: both tools
    set every input connector before each step, from a connection or with a value of their own,
    while the scene means the FMU's start value."""
    return causality == "input" and name.partition("[")[0] in OPTIONAL_INPUTS \
        and f"{unit}.{name}" not in system.connections and f"{unit}.{name}" not in system.inputs


def ssd_text(scene: Scene, signal_fmu: Path | None = None) -> str:
    """SystemStructure.ssd of a scene whose units are all FMUs (its input signals become
    Signal components, ``signal_fmu`` or build/Signal.fmu)."""
    for u in scene.units:
        if u.fmu is None:
            raise MasterError(f"{scene.path}: unit '{u.name}' is not an FMU; an SSP needs FMUs")
    system = as_signal_units(scene, signal_fmu or paths.signal_fmu())
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<ssd:SystemStructureDescription {NS} version="1.0" name={_attr(scene.name)}>',
             f'  <ssd:System name={_attr(scene.name)}>', '    <ssd:Elements>']
    for u in system.units:
        assert u.fmu is not None
        _, table = describe_fmu(u.fmu)
        lines += [f'      <ssd:Component name={_attr(u.name)} '
                  f'type="application/x-fmu-sharedlibrary" source="resources/{u.fmu.name}">',
                  '        <ssd:Connectors>']
        for name, info in table.items():
            if _loose_optional_input(system, u.name, name, info.causality):
                continue
            if info.causality in ("input", "output") and info.type == "Real":
                lines.append(f'          <ssd:Connector name={_attr(name)} '
                             f'kind="{info.causality}"><ssc:Real/></ssd:Connector>')
        lines.append('        </ssd:Connectors>')
        if u.parameters:
            lines += ['        <ssd:ParameterBindings>', '          <ssd:ParameterBinding>',
                      '            <ssd:ParameterValues>',
                      f'              <ssv:ParameterSet version="1.0" name="{PARAMETER_SET}">',
                      '                <ssv:Parameters>']
            lines += ["    " + _parameter(k, v) for k, v in u.parameters.items()]
            lines += ['                </ssv:Parameters>', '              </ssv:ParameterSet>',
                      '            </ssd:ParameterValues>', '          </ssd:ParameterBinding>',
                      '        </ssd:ParameterBindings>']
        lines.append('      </ssd:Component>')
    lines += ['    </ssd:Elements>', '    <ssd:Connections>']
    for dst, src in system.connections.items():
        du, dn = dst.split(".", 1)
        su, sn = src.split(".", 1)
        lines.append(f'      <ssd:Connection startElement={_attr(su)} '
                     f'startConnector={_attr(sn)} endElement={_attr(du)} '
                     f'endConnector={_attr(dn)}/>')
    lines += ['    </ssd:Connections>', '  </ssd:System>',
              f'  <ssd:DefaultExperiment startTime="{scene.start_time!r}" '
              f'stopTime="{scene.stop_time!r}"/>', '</ssd:SystemStructureDescription>', '']
    return "\n".join(lines)


def write_ssp(scene: Scene, path: Path, signal_fmu: Path | None = None) -> Path:
    """The scene as an .ssp file (the FMUs copied into resources/)."""
    fmus = {u.fmu for u in scene.units if u.fmu is not None}
    if scene.inputs:
        fmus.add(signal_fmu or paths.signal_fmu())
    text = ssd_text(scene, signal_fmu)
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", text)
        for fmu in sorted(fmus):
            z.write(fmu, f"resources/{fmu.name}")
    return path


def _steps(scene: Scene) -> int:
    return int(round((scene.stop_time - scene.start_time) / scene.step))


def run_fmpy(scene: Scene, ssp: Path) -> dict[str, np.ndarray]:
    """Runs an .ssp with fmpy's SSP simulator at the scene's step; returns {name: column},
    "time" and the component connectors ("arm.l[1]", ...), rows after each step."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd

    ssd = read_ssd(str(ssp))
    merged = ParameterSet(name=PARAMETER_SET)
    for comp in ssd.system.elements:
        for binding in comp.parameterBindings:
            for pset in binding.parameterValues:
                for p in pset.parameters:
                    value = p.value == "true" if p.type == "Boolean" else p.value
                    merged.parameters.append(Parameter(name=f"{comp.name}.{p.name}",
                                                       type=p.type, value=value))
    # fmpy advances time by repeated addition; stop half a step early so that it takes
    # exactly the scene's number of steps
    stop = scene.start_time + (_steps(scene) - 0.5) * scene.step
    res: Any = simulate_ssp(str(ssp), start_time=scene.start_time, stop_time=stop,
                            step_size=scene.step, parameter_set=merged)
    return {name: np.asarray(res[name]) for name in res.dtype.names}


def run_ecos(scene: Scene, ssp: Path, variables: list[str]) -> dict[str, np.ndarray]:
    """Runs an .ssp with ecos (ecospy) at the scene's step, with the parameter set applied at
    initialisation; returns "time" and the variables ("arm.l[1]", ...), read after each step.

    ecos reads a unit's outputs after its step and passes them on, but a direct-feedthrough
    output got after the whole step is already re-evaluated at the inputs just passed to it;
    so a variable that feeds a connection is read at the input it feeds (the value passed on,
    what fmpy records)."""
    from ecospy import EcosSimulation

    fed: dict[str, str] = {}
    for dst, src in scene.connections.items():
        fed.setdefault(src, dst)
    ids = [fed.get(v, v).replace(".", "::", 1) for v in variables]
    sim = EcosSimulation(ssp_path=str(ssp), step_size=scene.step)
    try:
        sim.init(scene.start_time, PARAMETER_SET)
        rows = []
        for _ in range(_steps(scene)):
            t = sim.step()
            rows.append([t] + [sim.get_real(i) for i in ids])
        sim.terminate()
    finally:
        sim.free()
    data = np.array(rows)
    return {"time": data[:, 0], **{v: data[:, j] for j, v in enumerate(variables, 1)}}


def master_as_ssp(scene: Scene, signal_fmu: Path | None = None) -> Any:
    """The master on the system the SSP holds (Signal units, the tools' delayed-Jacobi
    schedule, no stop time told to the FMUs: with overstep the arm's last internal step
    depends on it), every step recorded: its rows from the second on are the tools' rows."""
    system = as_signal_units(scene, signal_fmu or paths.signal_fmu())
    return run_scene(dataclasses.replace(system, algorithm="delayed-jacobi", rollback=False,
                                         tell_stop_time=False, record_every=1, record=tuple(
                                             v for v in scene.record if v not in scene.inputs)))


def compare_with_master(scene: Scene, out: Path, quiet: bool = False) -> str:
    """Writes the scene as out/<scene>/<scene>.ssp, runs it with fmpy's SSP simulator and with
    ecos, and compares with the master on the same system and schedule and under the scene's
    own; returns the Markdown table of the largest differences."""
    path = write_ssp(scene, out / scene.name / f"{scene.name}.ssp")
    outputs = [v for v in scene.record if v not in scene.inputs and v not in scene.connections]
    if not quiet:
        print(f"  {path}: running with fmpy's SSP simulator and ecos ...", file=sys.stderr,
              flush=True)
    fmpy_res = run_fmpy(scene, path)
    ecos_res = run_ecos(scene, path, outputs)
    same = master_as_ssp(scene)
    own = run_scene(dataclasses.replace(scene, record_every=1))
    lines = [f"SSP `{path.name}` ({len(fmpy_res['time'])} steps of {scene.step:g} s), fmpy and "
             "ecos against the master:", "",
             "| variable | fmpy - ecos | fmpy - master delayed-jacobi | "
             f"fmpy - master {scene.algorithm} |", "|---|---|---|---|"]
    for v in outputs:
        a = fmpy_res[v]
        lines.append(f"| `{v}` | {np.abs(a - ecos_res[v]).max():.3g} | "
                     f"{np.abs(a - same.column(v)[1:]).max():.3g} | "
                     f"{np.abs(a - own.column(v)[1:]).max():.3g} |")
    return "\n".join(lines) + "\n"
