"""A sample of FMI 2.0 state-machine cells through fmpy's FMU2Slave (the full matrix is
tests/state_matrix.rs): illegal calls raise, a NaN input is refused with a logged message
naming the variable, a wrong GUID is refused at instantiation."""
import math

import pytest
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from loop_helpers import fmu_path

FMUS = ["tsmcspo.fmu", "hydraulic_servo.fmu", "valve_amplifier.fmu"]


class Captured:
    """FMU log messages (the FMUs pass no printf arguments, so the fixed ones suffice)."""

    def __init__(self):
        self.messages = []
        self.callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)

    def _log(self, env, name, status, category, message):
        self.messages.append((status, (category or b"").decode(), (message or b"").decode().replace("%%", "%")))

    def text(self):
        return "\n".join(m for _, _, m in self.messages)


def slave(name, guid=None, captured=None):
    path = fmu_path(name)
    md = read_model_description(path)
    fmu = FMU2Slave(guid=guid or md.guid, unzipDirectory=extract(path),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="calls")
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    if captured is None:
        fmu.instantiate()
    else:
        fmu.instantiate(callbacks=captured.callbacks, loggingOn=True)
    return fmu, vrs


@pytest.mark.parametrize("name", FMUS)
def test_do_step_before_initialization_raises(name):
    fmu, _ = slave(name)
    with pytest.raises(Exception):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.002)
    fmu.freeInstance()


@pytest.mark.parametrize("name", FMUS)
def test_outputs_after_initialization_and_no_step_after_terminate(name):
    fmu, vrs = slave(name)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    out = {"tsmcspo.fmu": "u", "hydraulic_servo.fmu": "theta", "valve_amplifier.fmu": "i_a"}[name]
    assert math.isfinite(fmu.getReal([vrs[out]])[0])
    fmu.terminate()
    with pytest.raises(Exception):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.002)
    fmu.freeInstance()


@pytest.mark.parametrize("name,var", [("tsmcspo.fmu", "theta"), ("tsmcspo.fmu", "omega"),
                                      ("hydraulic_servo.fmu", "u"), ("valve_amplifier.fmu", "u")])
def test_nan_input_is_refused_with_a_message(name, var):
    cap = Captured()
    fmu, vrs = slave(name, captured=cap)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    refused = False
    try:
        fmu.setReal([vrs[var]], [float("nan")])
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.002)
    except Exception:
        refused = True
    assert refused, "a NaN input gave fmi2OK"
    assert any(status in (2, 3) for status, _, _ in cap.messages), cap.messages
    assert var in cap.text(), cap.text()
    fmu.freeInstance()


@pytest.mark.parametrize("name", FMUS)
def test_wrong_guid_is_refused(name):
    with pytest.raises(Exception):
        slave(name, guid="{00000000-0000-0000-0000-000000000000}")
