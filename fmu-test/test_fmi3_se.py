"""The controller's FMI 3.0 Scheduled Execution FMU (target/fmu/fmi3/tsmcspo_clocked.fmu) in
fmpy's FMU3ScheduledExecution, with the plant in FMI 3.0 Co-Simulation: it validates, its clock's
interval is the parameter Ts, and the loop activating the clock at every tick gives the
Co-Simulation loop with h = Ts bit for bit, for all four laws, so Table 2 as test_loop.py checks
it; the native master runs it too (`closed-loop run --controller-interface scheduled-execution`)."""
import ctypes
import os
import re
import shutil
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3ScheduledExecution, fmi3Float64, fmi3IntervalQualifier, fmi3ValueReference
from fmpy.validation import validate_fmu

from loop_helpers import COLUMNS, LAWS, fmu_path, metrics, native_run, script_loop, section4
from test_fmi3_cs import Slave3, fmu3_path

CLOCKED = "tsmcspo_clocked"


def clocked_path():
    fmu_path("tsmcspo.fmu")  # packs every archive
    path = os.path.join(os.path.dirname(fmu3_path("tsmcspo")), f"{CLOCKED}.fmu")
    assert os.path.exists(path), path
    return path
INTERVAL_CHANGED, INTERVAL_UNCHANGED = 2, 1


class Clocked:
    """The clocked controller in FMU3ScheduledExecution, with variables by name."""

    def __init__(self, messages=None):
        path = clocked_path()
        self.md = read_model_description(path)
        self.unzip = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU3ScheduledExecution(guid=self.md.instantiationToken, unzipDirectory=self.unzip,
                                          modelIdentifier=self.md.scheduledExecution.modelIdentifier,
                                          instanceName="controller")
        log = None
        if messages is not None:
            def log(env, status, category, message):
                messages.append((status, message.decode()))
        self.fmu.instantiate(loggingOn=messages is not None, logMessage=log)
        self.clock = self.vars["sample"].valueReference

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Int32":
            self.fmu.setInt32([v.valueReference], [int(value)])
        else:
            self.fmu.setFloat64([v.valueReference], [float(value)])

    def interval_and_shift(self):
        vrs = (fmi3ValueReference * 1)(self.clock)
        interval, qualifier, shift = (fmi3Float64 * 1)(), (fmi3IntervalQualifier * 1)(), (fmi3Float64 * 1)()
        self.fmu.getIntervalDecimal(vrs, interval, qualifier)
        self.fmu.getShiftDecimal(vrs, shift)
        return interval[0], qualifier[0], shift[0]

    def free(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip, ignore_errors=True)


def scheduled_loop(cfg, t_end=40.0):
    """`loop_helpers.script_loop` with the controller in Scheduled Execution: the interval and
    shift read in Initialization Mode, then at each tick t_k = shift + k*interval: plant outputs
    -> controller inputs, fmi3ActivateModelPartition(sample, t_k), u -> plant, plant doStep over
    one interval."""
    c, p = Clocked(), Slave3("hydraulic_servo.fmu", "plant")
    try:
        for k, v in cfg["controller"].items():
            c.set(k, v)
        for k, v in cfg["plant"].items():
            p.set(k, v)
        p.fmu.setupExperiment(startTime=0.0, stopTime=t_end)
        p_out = [p.vr("theta"), p.vr("theta_meas"), p.vr("omega")]
        c_in = [c.vr("theta"), c.vr("omega")]
        c_out = [c.vr(n) for n in ["u", "theta_d", "omega_d", "theta_hat", "omega_hat", "psi_hat", "s_hat"]]
        enc = cfg.get("encoder", False)
        p.fmu.enterInitializationMode()
        p.fmu.exitInitializationMode()
        y = p.fmu.getReal(p_out)
        c.fmu.enterInitializationMode(startTime=0.0, stopTime=t_end)
        c.fmu.setFloat64(c_in, [y[1] if enc else y[0], y[2]])
        h, qualifier, shift = c.interval_and_shift()
        assert qualifier == INTERVAL_CHANGED
        c.fmu.exitInitializationMode()
        n = int(round(t_end / h))
        rows = np.empty((n, len(COLUMNS)))
        for k in range(n):
            t = shift + k * h
            y = p.fmu.getReal(p_out)
            c.fmu.setFloat64(c_in, [y[1] if enc else y[0], y[2]])
            c.fmu.activateModelPartition(c.clock, t)
            o = c.fmu.getFloat64(c_out)
            p.fmu.setReal([p.vr("u")], o[:1])
            p.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            rows[k] = [t, o[1], o[2], y[0], y[1], y[2], o[0], o[3], o[4], o[5], o[6], y[0] - o[1]]
        c.fmu.terminate()
    finally:
        c.free()
        p.free()
    return {name: rows[:, i] for i, name in enumerate(COLUMNS)}


def test_clocked_fmu_validates_and_declares_its_clock():
    path = clocked_path()
    assert validate_fmu(path) == []
    md = read_model_description(path)
    assert md.scheduledExecution.modelIdentifier == CLOCKED
    assert md.coSimulation is None and md.modelExchange is None
    clock = next(v for v in md.modelVariables if v.type == "Clock")
    assert (clock.name, clock.causality, clock.intervalVariability) == ("sample", "input", "fixed")
    assert clock.intervalDecimal is None
    # The same variables as the Co-Simulation controller, inputs and outputs clocked by sample.
    cs = read_model_description(fmu3_path("tsmcspo"))
    assert {v.name for v in md.modelVariables} == {v.name for v in cs.modelVariables} | {"sample"}
    for v in md.modelVariables:
        if v.causality in ("input", "output") and v is not clock:
            assert [c.name for c in v.clocks] == ["sample"], v.name
    for o in md.outputs:
        assert clock in o.dependencies, o.variable.name
    assert md.instantiationToken != cs.instantiationToken
    with zipfile.ZipFile(path) as z, zipfile.ZipFile(fmu3_path("tsmcspo")) as zc:
        # The very binary of the Co-Simulation FMU, under the clocked FMU's name.
        for tup, suffix in [("x86_64-linux", "so"), ("x86_64-windows", "dll")]:
            assert z.read(f"binaries/{tup}/{CLOCKED}.{suffix}") == zc.read(f"binaries/{tup}/tsmcspo.{suffix}")
        html = z.read("documentation/index.html").decode()
        assert "FMI 3.0 Scheduled Execution FMU" in html and md.instantiationToken in html
        # Each variable as the XML declares it: its variability, and its clocks in the clock column.
        rows = {m.group(1): m.group(2).split("</td><td>")
                for m in re.finditer(r"<tr><td><code>([^<]*)</code></td><td>(.*)</td></tr>", html)}
        for v in md.modelVariables:
            cells = rows[v.name]
            assert cells[3] == v.variability, (v.name, cells)
            assert cells[4] == " ".join(c.name for c in v.clocks or []), (v.name, cells)


def test_interval_is_the_parameter_ts():
    c = Clocked()
    try:
        c.set("Ts", 0.001)
        c.fmu.enterInitializationMode(startTime=0.5)
        assert c.interval_and_shift() == (0.001, INTERVAL_CHANGED, 0.0)
        c.fmu.exitInitializationMode()
        # A fixed clock: unchanged once initialized; the first tick is the start time.
        assert c.interval_and_shift() == (0.001, INTERVAL_UNCHANGED, 0.0)
        c.fmu.activateModelPartition(c.clock, 0.5)
        c.fmu.activateModelPartition(c.clock, 0.501)
    finally:
        c.free()


def test_a_wrong_tick_and_the_interval_setter_are_refused_with_the_reason():
    messages = []
    c = Clocked(messages)
    try:
        c.fmu.enterInitializationMode(startTime=0.0)
        with pytest.raises(Exception):
            c.fmu.setIntervalDecimal((fmi3ValueReference * 1)(c.clock), (fmi3Float64 * 1)(0.01))
        assert "set Ts" in messages[-1][1], messages
        c.fmu.freeInstance()
        shutil.rmtree(c.unzip, ignore_errors=True)
        c = Clocked(messages)
        c.fmu.enterInitializationMode(startTime=0.0)
        c.fmu.exitInitializationMode()
        c.fmu.activateModelPartition(c.clock, 0.0)
        with pytest.raises(Exception):
            c.fmu.activateModelPartition(c.clock, 0.004)  # skips the tick at 0.002
        assert "t = 0.004" in messages[-1][1] and "t = 0.002" in messages[-1][1], messages
        assert "sample" in messages[-1][1]
    finally:
        c.free()


def test_cs_and_clocked_tokens_are_not_interchangeable():
    messages = []
    cs = read_model_description(fmu3_path("tsmcspo"))
    unzip = extract(clocked_path())
    try:
        fmu = FMU3ScheduledExecution(guid=cs.instantiationToken, unzipDirectory=unzip,
                                     modelIdentifier=CLOCKED, instanceName="wrong")
        with pytest.raises(Exception):
            fmu.instantiate(logMessage=lambda env, status, cat, m: messages.append(m.decode()))
        assert "fmi3InstantiateCoSimulation" in messages[-1], messages
    finally:
        shutil.rmtree(unzip, ignore_errors=True)


@pytest.fixture(scope="module")
def loops():
    return {law: (scheduled_loop(section4(law)), script_loop(section4(law), slave=Slave3)) for law in LAWS}


@pytest.mark.parametrize("law", list(LAWS))
def test_scheduled_loop_gives_the_cs_loop_bit_for_bit(loops, law):
    se, cs = loops[law]
    assert len(se["t"]) == len(cs["t"]) == 20000
    for k in COLUMNS:
        assert np.array_equal(se[k], cs[k]), (law, k, np.max(np.abs(se[k] - cs[k])))
    print(law, "max |se - cs| =", max(np.max(np.abs(se[k] - cs[k])) for k in COLUMNS), "over", len(se["t"]), "steps")


def test_scheduled_loop_reproduces_table2(loops):
    m = {law: metrics(se["t"], se["e"]) for law, (se, _) in loops.items()}
    print(m)
    assert m["TSMCSPO"]["steady_state"] < 1e-4, m
    assert m["SMCSPO"]["steady_state"] < 1e-4, m
    assert 4.0 * m["TSMCSPO"]["max_error"] <= m["SMCSPO"]["max_error"], m
    assert abs(m["SMC"]["steady_state"] / 0.0432 - 1.0) <= 0.10, m
    for law, paper in [("SMC", 0.134), ("SMCSPO", 0.0372), ("TSMCSPO", 0.0042)]:
        assert paper / 2 <= m[law]["max_error"] <= paper * 2, (law, m[law])


@pytest.mark.parametrize("law", list(LAWS))
def test_native_master_runs_the_clocked_controller_bit_for_bit(law):
    """`closed-loop run --controller-interface scheduled-execution`: the native master drives the
    clocked FMU (one tick per step) and writes the CSV of the FMI 2.0 Co-Simulation loop."""
    cs = native_run("--law", law)
    se = native_run("--law", law, "--controller-interface", "scheduled-execution")
    assert len(se["t"]) == 20000
    for k in cs:
        assert np.array_equal(se[k], cs[k]), (law, k)
