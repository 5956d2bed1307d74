"""The plant as Model Exchange, in FMI 2.0 (target/fmu/hydraulic_servo.fmu) and FMI 3.0
(target/fmu/fmi3/hydraulic_servo.fmu), each declaring <ModelExchange> beside <CoSimulation>,
integrated by fmpy's CVode at rtol 1e-8: in both standards it agrees with the
Co-Simulation plant to 1e-6 rad on the accuracy cases of test_plant_accuracy.py (sine, step,
ramp into the end stop, each 5 s with u held over every 2 ms communication step), and the closed
loop with the controller in Co-Simulation and the plant in Model Exchange reproduces Table 2."""
import shutil

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Model
from fmpy.sundials import CVodeSolver

from loop_helpers import LAWS, fmu_path, metrics, script_loop, section4
from test_fmi3_cs import Slave3, fmu3_path

H = 0.002
RTOL = 1e-8
TOL_THETA = 1e-6


# The same plant in both standards: one shared library, one model, one state table.
PLANT = {
    "fmi2": lambda: fmu_path("hydraulic_servo.fmu"),
    "fmi3": lambda: fmu3_path("hydraulic_servo"),
}


@pytest.mark.parametrize("standard", list(PLANT))
def test_model_exchange_interface_is_declared(standard):
    md = read_model_description(PLANT[standard]())
    assert md.modelExchange.modelIdentifier == "hydraulic_servo"
    assert md.numberOfContinuousStates == 5
    assert md.numberOfEventIndicators == 4
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states == ["x_p", "v_p", "p1", "p2", "x_v"]


def held(t_end, u):
    """u(t_k) held over [t_k, t_k + h): a table with a step at every communication point."""
    t = np.arange(0.0, t_end + 1e-9, H)
    values = u(t)
    tt = np.repeat(t, 2)[1:]
    uu = np.repeat(values, 2)[:-1]
    return np.array(list(zip(tt, uu)), dtype=[("time", np.float64), ("u", np.float64)])


def on_grid(r):
    """The rows at the communication points, the last one at each: ME results also record
    both sides of every input event and the state events (end-stop contact) in between."""
    t = r["time"]
    last = np.append(t[1:] != t[:-1], True)
    k = np.round(t / H)
    return r[last & (np.abs(t - k * H) <= 1e-12)]


CASES = {
    "sine": lambda t: 2.0 * np.sin(2.0 * np.pi * 2.0 * t),
    "step": lambda t: np.where(t > 0.0, 1.0, 0.0),
    "ramp_into_stop": lambda t: 1.0 * t,
}


@pytest.mark.parametrize("standard", list(PLANT))
@pytest.mark.parametrize("case", list(CASES))
def test_cvode_model_exchange_agrees_with_co_simulation(case, standard):
    signal = held(5.0, CASES[case])
    kwargs = dict(stop_time=5.0, output_interval=H, input=signal, output=["theta", "x_p", "p1", "F_stop"])
    me = on_grid(simulate_fmu(PLANT[standard](), fmi_type="ModelExchange", solver="CVode",
                              relative_tolerance=RTOL, **kwargs))
    cs = on_grid(simulate_fmu(fmu_path("hydraulic_servo.fmu"), **kwargs))
    assert len(me) == len(cs) == 2501
    assert np.array_equal(me["time"], cs["time"])
    err = np.abs(me["theta"] - cs["theta"])
    contact = np.nonzero((me["F_stop"] != 0.0) | (cs["F_stop"] != 0.0))[0]
    print(f"{standard} {case}: max |theta_ME - theta_CS| = {err.max():.3g} rad, contact from "
          f"{me['time'][contact[0]] if len(contact) else None}")
    if case == "ramp_into_stop":
        assert len(contact) > 0, "the ramp reaches the end stop"
    assert err.max() <= TOL_THETA, err.max()


class Plant:
    """The plant as an FMU3Model integrated by CVode over each communication step, with the
    input held: enterEventMode, set u, updateDiscreteStates, enterContinuousTimeMode, then
    integrate (handling state events) to t + h."""

    def __init__(self, params):
        path = fmu3_path("hydraulic_servo")
        self.md = read_model_description(path)
        self.unzip = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU3Model(guid=self.md.instantiationToken, unzipDirectory=self.unzip,
                             modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName="plant")
        self.fmu.instantiate()
        for name, value in params.items():
            self.fmu.setInt32([self.vr[name]], [int(value)])
        self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()
        self.event_iteration()
        self.fmu.enterContinuousTimeMode()
        self.solver = CVodeSolver(nx=5, nz=4, get_x=self.fmu.getContinuousStates,
                                  set_x=self.fmu.setContinuousStates,
                                  get_dx=self.fmu.getContinuousStateDerivatives,
                                  get_z=self.fmu.getEventIndicators,
                                  get_nominals=self.fmu.getNominalsOfContinuousStates,
                                  set_time=self.fmu.setTime, input=self, startTime=0.0,
                                  maxStep=H, relativeTolerance=RTOL)

    def apply(self, *args, **kwargs):
        """The solver's input hook: u is set at the communication points only."""

    def event_iteration(self):
        need = True
        while need:
            need, terminate, _, _, _, _ = self.fmu.updateDiscreteStates()
            assert not terminate

    def get(self, names):
        return self.fmu.getFloat64([self.vr[n] for n in names])

    def step(self, t, u):
        self.fmu.enterEventMode()
        self.fmu.setFloat64([self.vr["u"]], [u])
        self.event_iteration()
        self.fmu.enterContinuousTimeMode()
        self.solver.reset(t)
        t_end = t + H
        while t < t_end and not np.isclose(t, t_end, rtol=0, atol=1e-12):
            state_event, _, t = self.solver.step(t, t_end)
            self.fmu.setTime(t)
            if state_event:
                self.fmu.enterEventMode()
                self.event_iteration()
                self.fmu.enterContinuousTimeMode()
                self.solver.reset(t)
        self.fmu.setTime(t_end)

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip, ignore_errors=True)


def mixed_loop(cfg, t_end=40.0):
    """script_loop's coupling, call for call, with the controller as FMI 3.0 CS and the plant
    as FMI 3.0 ME."""
    c = Slave3("tsmcspo.fmu", "controller")
    p = Plant(cfg["plant"])
    try:
        for k, v in cfg["controller"].items():
            c.set(k, v)
        c.fmu.setupExperiment(startTime=0.0, stopTime=t_end)
        c_in = [c.vr("theta"), c.vr("omega")]
        c_out = [c.vr(n) for n in ["u", "theta_d"]]
        y = p.get(["theta", "omega"])
        c.fmu.enterInitializationMode()
        c.fmu.setReal(c_in, y)
        c.fmu.exitInitializationMode()
        n = int(round(t_end / H))
        t_log, theta, e = np.empty(n), np.empty(n), np.empty(n)
        for k in range(n):
            t = k * H
            y = p.get(["theta", "omega"])
            c.fmu.setReal(c_in, y)
            c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
            u, theta_d = c.fmu.getReal(c_out)
            p.step(t, u)
            t_log[k], theta[k], e[k] = t, y[0], y[0] - theta_d
    finally:
        c.free()
        p.free()
    return {"t": t_log, "theta": theta, "e": e}


@pytest.mark.parametrize("law", ["SMC", "SMCSPO", "TSMCSPO"])
def test_controller_cs_with_plant_me_reproduces_table2(law):
    cs = script_loop(section4(law))
    mixed = mixed_loop(section4(law))
    assert np.array_equal(cs["t"], mixed["t"])
    d = np.max(np.abs(cs["theta"] - mixed["theta"]))
    m_cs, m_me = metrics(cs["t"], cs["e"]), metrics(mixed["t"], mixed["e"])
    print(law, "max |theta_ME - theta_CS| =", d, "ME:", m_me, "CS:", m_cs)
    assert d <= 1e-6, d
    paper = {"SMC": 0.134, "SMCSPO": 0.0372, "TSMCSPO": 0.0042}[law]
    assert paper / 2 <= m_me["max_error"] <= paper * 2, m_me
    assert abs(m_me["max_error"] - m_cs["max_error"]) <= 1e-6 * 180 / np.pi
