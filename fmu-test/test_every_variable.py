"""Every declared variable answers, in every shipped FMU (target/fmu/*.fmu, FMI 2.0, and
target/fmu/fmi3/*.fmu, FMI 3.0) and through every interface its modelDescription declares
(Co-Simulation, Model Exchange, Scheduled Execution): after initialization and after one step,
a get of every declared variable succeeds with a finite value (locals and derivatives too, in
Co-Simulation as well: masters such as OSP libcosim read every variable through their
observer), and every variable the master may set is set to its start value, in Initialization
Mode and again after the step where causality and variability allow it.

In Model Exchange the derivatives and event indicators read by value reference equal the
arrays of fmi2GetDerivatives / fmi3GetContinuousStateDerivatives and fmi3GetEventIndicators."""
import ctypes
import glob
import math
import os
import shutil

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3ScheduledExecution, FMU3Slave

from loop_helpers import fmu_path, target_dir

H = 0.002


def shipped_fmus():
    fmu_path("tsmcspo.fmu")  # packs every FMU
    root = os.path.join(target_dir(), "fmu")
    paths = sorted(glob.glob(os.path.join(root, "*.fmu")) + glob.glob(os.path.join(root, "fmi3", "*.fmu")))
    assert len(paths) >= 7, paths
    return paths


def cases():
    """(FMU path relative to target/fmu, interface) for every interface each FMU declares."""
    out = []
    for path in shipped_fmus():
        md = read_model_description(path)
        for interface in ("coSimulation", "modelExchange", "scheduledExecution"):
            if getattr(md, interface, None) is not None:
                out.append((os.path.relpath(path, os.path.join(target_dir(), "fmu")), interface))
    return out


# Collected when the module is imported: the list of FMUs is what the packing produced.
try:
    CASES = cases()
except Exception as e:  # the packing failed: one failing case that says why
    CASES = [(f"packing failed: {e}", "none")]


class Driver:
    """One instance of one interface, with typed get and set by variable."""

    def __init__(self, path, interface):
        self.md = read_model_description(path)
        self.fmi3 = self.md.fmiVersion.startswith("3")
        self.interface = interface
        self.unzip = extract(path)
        identifier = getattr(self.md, interface).modelIdentifier
        if self.fmi3:
            cls = {"coSimulation": FMU3Slave, "modelExchange": FMU3Model,
                   "scheduledExecution": FMU3ScheduledExecution}[interface]
            self.fmu = cls(guid=self.md.instantiationToken, unzipDirectory=self.unzip,
                           modelIdentifier=identifier, instanceName="every_variable")
        else:
            cls = {"coSimulation": FMU2Slave, "modelExchange": FMU2Model}[interface]
            self.fmu = cls(guid=self.md.guid, unzipDirectory=self.unzip,
                           modelIdentifier=identifier, instanceName="every_variable")
        self.fmu.instantiate()
        self.variables = [v for v in self.md.modelVariables if v.type != "Clock"]

    def get(self, v):
        f, r = self.fmu, [v.valueReference]
        if self.fmi3:
            return {"Float64": f.getFloat64, "Int32": f.getInt32, "Int64": f.getInt64,
                    "Enumeration": f.getInt64, "Boolean": f.getBoolean}[v.type](r)[0]
        return {"Real": f.getReal, "Integer": f.getInteger, "Enumeration": f.getInteger,
                "Boolean": f.getBoolean}[v.type](r)[0]

    def set(self, v, x):
        f, r = self.fmu, [v.valueReference]
        if self.fmi3:
            {"Float64": f.setFloat64, "Int32": f.setInt32, "Int64": f.setInt64,
             "Enumeration": f.setInt64, "Boolean": f.setBoolean}[v.type](r, [x])
        else:
            {"Real": f.setReal, "Integer": f.setInteger, "Enumeration": f.setInteger,
             "Boolean": f.setBoolean}[v.type](r, [x])

    def get_all(self, when):
        """Every declared variable, by name; each must answer with a finite value."""
        values = {}
        for v in self.variables:
            try:
                x = self.get(v)
            except Exception as e:
                raise AssertionError(f"{when}: get of {v.name} (value reference {v.valueReference}, "
                                     f"{v.causality}, {v.type}) failed: {e}") from e
            assert math.isfinite(float(x)), f"{when}: {v.name} = {x}"
            values[v.name] = x
        return values

    def set_starts(self, when, settable):
        """Sets every variable that `settable` admits to its start value."""
        done = []
        for v in self.variables:
            if v.start is None or not settable(v):
                continue
            start = v.start
            if v.type in ("Real", "Float64"):
                start = float(start)
            elif v.type == "Boolean":
                start = start in (True, "true", "1", 1)
            else:
                start = int(start)
            try:
                self.set(v, start)
            except Exception as e:
                raise AssertionError(f"{when}: set of {v.name} to its start {start} failed: {e}") from e
            done.append(v.name)
        return done

    def free(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip, ignore_errors=True)


def configurable(v):
    """Settable in Initialization Mode: inputs and parameters with an exact or approx start."""
    return v.causality in ("input", "parameter") and v.variability != "constant"


def settable_while_running(interface):
    """Settable after a step: inputs and tunable parameters (Model Exchange: the tunable ones
    in Event Mode, where this test sets them)."""
    return lambda v: v.causality == "input" or (v.causality == "parameter" and v.variability == "tunable")


def arrays(d):
    """The derivatives and event indicators of a Model Exchange instance through its arrays."""
    nx, nz = d.md.numberOfContinuousStates, d.md.numberOfEventIndicators
    dx, z = (ctypes.c_double * max(nx, 1))(), (ctypes.c_double * max(nz, 1))()
    if d.fmi3:
        d.fmu.getContinuousStateDerivatives(dx, nx)
        d.fmu.getEventIndicators(z, nz)
    else:
        d.fmu.getDerivatives(dx, nx)
        d.fmu.getEventIndicators(z, nz)
    return list(dx)[:nx], list(z)[:nz]


def check_model_exchange_arrays(d, values, when):
    dx, z = arrays(d)
    by_vr = {v.valueReference: v.name for v in d.variables}
    ders = [values[by_vr[der.variable.valueReference]] for der in d.md.derivatives]
    assert ders == dx, f"{when}: der(...) by value reference {ders} != the derivatives {dx}"
    if d.fmi3:
        indicators = [values[by_vr[e.variable.valueReference]] for e in d.md.eventIndicators]
        assert indicators == z, f"{when}: event indicators by value reference {indicators} != {z}"


def initialize(d):
    if d.fmi3:
        d.fmu.enterInitializationMode(startTime=0.0)
    else:
        d.fmu.setupExperiment(startTime=0.0)
        d.fmu.enterInitializationMode()
    set_in_init = d.set_starts("Initialization Mode", configurable)
    d.fmu.exitInitializationMode()
    if d.interface == "modelExchange":
        d.fmu.updateDiscreteStates() if d.fmi3 else d.fmu.newDiscreteStates()
        d.fmu.enterContinuousTimeMode()
    return set_in_init


def step(d):
    """One communication step, one activation or one explicit Euler step of h."""
    if d.interface == "coSimulation":
        d.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
    elif d.interface == "scheduledExecution":
        clock = next(v for v in d.md.modelVariables if v.type == "Clock")
        d.fmu.activateModelPartition(clock.valueReference, 0.0)
    else:
        nx = d.md.numberOfContinuousStates
        x, dx = (ctypes.c_double * nx)(), (ctypes.c_double * nx)()
        d.fmu.getContinuousStates(x, nx)
        if d.fmi3:
            d.fmu.getContinuousStateDerivatives(dx, nx)
        else:
            d.fmu.getDerivatives(dx, nx)
        d.fmu.setTime(H)
        d.fmu.setContinuousStates((ctypes.c_double * nx)(*[a + H * b for a, b in zip(x, dx)]), nx)
        d.fmu.completedIntegratorStep()


@pytest.mark.parametrize("fmu,interface", CASES)
def test_every_declared_variable_answers(fmu, interface):
    d = Driver(os.path.join(target_dir(), "fmu", fmu), interface)
    try:
        set_in_init = initialize(d)
        assert set_in_init, "no variable could be set in Initialization Mode"
        after_init = d.get_all("after initialization")
        if interface == "modelExchange":
            check_model_exchange_arrays(d, after_init, "after initialization")
        step(d)
        after_step = d.get_all("after a step")
        if interface == "modelExchange":
            check_model_exchange_arrays(d, after_step, "after a step")
            running = d.set_starts("Continuous-Time Mode", lambda v: v.causality == "input")
            d.fmu.enterEventMode()
            running += d.set_starts("Event Mode", settable_while_running(interface))
            d.fmu.updateDiscreteStates() if d.fmi3 else d.fmu.newDiscreteStates()
            d.fmu.enterContinuousTimeMode()
        else:
            running = d.set_starts("after a step", settable_while_running(interface))
        assert running, "no input or tunable parameter could be set after a step"
        d.get_all("after setting the start values")
        d.fmu.terminate()
    finally:
        d.free()


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
def test_plant_derivatives_in_co_simulation_are_the_model_s(standard):
    """In Co-Simulation the plant's der(x_p) is its piston velocity v_p, and (FMI 3.0)
    z_stop_high is stroke - x_p: the values a master's observer reads are the model's."""
    path = fmu_path("hydraulic_servo.fmu") if standard == "fmi2" else \
        os.path.join(target_dir(), "fmu", "fmi3", "hydraulic_servo.fmu")
    d = Driver(path, "coSimulation")
    by_name = {v.name: v for v in d.variables}
    try:
        initialize(d)
        d.set(by_name["u"], 2.0)
        for k in range(50):
            d.fmu.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        values = d.get_all("after 50 steps")
        assert values["v_p"] > 1e-4, values["v_p"]
        assert values["der(x_p)"] == pytest.approx(values["v_p"], rel=1e-12)
        if standard == "fmi3":
            assert values["z_stop_high"] == pytest.approx(values["stroke"] - values["x_p"], rel=1e-12)
        d.fmu.terminate()
    finally:
        d.free()
