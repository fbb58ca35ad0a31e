"""The paper's discontinuous limit law pushed into l_max: its force jumps from
k1 l_max = 31 N to k2 l_max = 44 kN, so a push between the two holds the
actuator on the limit in a sliding motion whose switches come ever faster.
With limit events on, the FMU must not chase them forever (a host would
hang): it returns fmi2Discard with a message that says why, and the state
it stopped at stays finite and on the limit."""
from __future__ import annotations

import math

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2Discard, fmi2LastSuccessfulTime

from support import build

FMU = build.fmu("ContinuumArm")


@pytest.mark.parametrize("force", [50.0, 500.0])
def test_chattering_paper_law_gives_a_clean_discard(force, tmp_path):
    md = read_model_description(str(FMU))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(FMU), str(tmp_path)),
                      modelIdentifier="ContinuumArm", instanceName="chatter")
    slave.instantiate(loggingOn=False)
    slave.setBoolean([vr["in_water"], vr["limit_events"]], [True, True])
    slave.setInteger([vr["limit_law"]], [1])
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    slave.setReal([vr["tau_e[1]"]], [force])
    t, h, status = 0.0, 1e-3, None
    for _ in range(1000):
        try:
            slave.doStep(t, h)
        except FMICallException as e:
            status = e.status
            break
        t += h
    assert status == fmi2Discard
    assert t < 0.2  # it reached the limit and stopped there, long before 1 s
    last = slave.getRealStatus(fmi2LastSuccessfulTime)
    assert t <= last < t + h
    l1 = slave.getReal([vr["l[1]"]])[0]
    assert math.isfinite(l1) and abs(l1 - 0.044) < 1e-4
    slave.terminate()
    slave.freeInstance()
