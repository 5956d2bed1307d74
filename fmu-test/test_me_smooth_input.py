"""The nonlinear plant in Model Exchange under a smooth input: a 2 V 2 Hz sine interpolated
linearly between its 2 ms samples (not held), CVode at rtol 1e-8, 5 s.

fmpy 0.3.32's `simulate_fmu` and the Reference FMUs' fmusim stop there with `mxstep steps
taken before reaching tout` (at t = 0.21 s): both set a continuous input only in CVode's root
function, which CVode calls once per accepted step, so the right-hand side sees u held at the
last step's end and jumping at the next; the chamber pressures answer u at once
(dP/dt / du = beta/V * kv * sqrt(dp), about 4e8 Pa/s per V here, against an absolute tolerance
of 0.1 Pa), and CVode shrinks its steps below 4 us to follow the jumps. Held inputs pass (each
step of the table is an input event that restarts CVode). The plant itself integrates the
case: with the input set at the time of every right-hand-side evaluation, as the standard
means a continuous input, CVode runs the 5 s at rtol 1e-8 in both standards, and agrees with
the Co-Simulation plant. README "Model Exchange under a smooth input" says what an fmpy user
does (a held input table, or this loop)."""
import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model
from fmpy.sundials import CVodeSolver

from loop_helpers import fmu_path
from test_fmi3_cs import fmu3_path

H = 0.002
T_END = 5.0
RTOL = 1e-8
GRID = np.arange(0.0, T_END + 1e-9, H)
SAMPLES = 2.0 * np.sin(2.0 * np.pi * 2.0 * GRID)


def u(t):
    """The sine's 2 ms samples, interpolated linearly (fmpy's reading of an input table)."""
    return float(np.interp(t, GRID, SAMPLES))


class Plant:
    """The plant FMU in Model Exchange, FMI 2.0 or 3.0, in Continuous-Time Mode at t = 0."""
    def __init__(self, path, fmi3):
        md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmi3 = fmi3
        model = FMU3Model if fmi3 else FMU2Model
        self.fmu = model(guid=md.guid, unzipDirectory=extract(path),
                         modelIdentifier=md.modelExchange.modelIdentifier, instanceName="plant")
        self.fmu.instantiate()
        if fmi3:
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.update_discrete_states()
        self.fmu.enterContinuousTimeMode()
        self.get_dx = self.fmu.getContinuousStateDerivatives if fmi3 else self.fmu.getDerivatives
        self.nominals = self.fmu.getNominalsOfContinuousStates

    def update_discrete_states(self):
        (self.fmu.updateDiscreteStates if self.fmi3 else self.fmu.newDiscreteStates)()

    def set_u(self, value):
        (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)([self.vr["u"]], [value])

    def get(self, name):
        return (self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)([self.vr[name]])[0]

    def event(self):
        self.fmu.enterEventMode()
        self.update_discrete_states()
        self.fmu.enterContinuousTimeMode()


class RootFunctionInput:
    """How fmpy's `simulate_fmu` and fmusim set a continuous input: in the root function only."""
    def __init__(self, plant, enabled):
        self.plant, self.enabled = plant, enabled

    def apply(self, t, **_):
        if self.enabled:
            self.plant.set_u(u(t))


def run(plant, input_at_every_evaluation=True):
    """CVode over [0, T_END] with u(t) set at the time of every right-hand-side evaluation
    (else only in the root function, as fmpy and fmusim do); theta on the 2 ms grid."""
    fmu = plant.fmu

    def set_time(t):
        fmu.setTime(t)
        if input_at_every_evaluation:
            plant.set_u(u(t))

    root_input = RootFunctionInput(plant, not input_at_every_evaluation)
    solver = CVodeSolver(nx=5, nz=4, get_x=fmu.getContinuousStates, set_x=fmu.setContinuousStates,
                         get_dx=plant.get_dx, get_z=fmu.getEventIndicators, input=root_input,
                         get_nominals=plant.nominals, set_time=set_time, startTime=0.0,
                         maxStep=T_END / 50, relativeTolerance=RTOL)
    t, theta = 0.0, [plant.get("theta")]
    for k in range(1, len(GRID)):
        while t < GRID[k] - 1e-12:
            event, _, t = solver.step(t, GRID[k])
            if event:
                set_time(t)
                plant.set_u(u(t))
                plant.event()
                solver.reset(t)
        set_time(t)
        plant.set_u(u(t))
        theta.append(plant.get("theta"))
    return np.array(theta)


PLANTS = {"fmi2": lambda: Plant(fmu_path("hydraulic_servo.fmu"), fmi3=False),
          "fmi3": lambda: Plant(fmu3_path("hydraulic_servo"), fmi3=True)}


@pytest.fixture(scope="module")
def smooth():
    return {standard: run(make()) for standard, make in PLANTS.items()}


def test_cvode_integrates_the_interpolated_sine_in_both_standards(smooth):
    for standard, theta in smooth.items():
        assert len(theta) == len(GRID) and np.all(np.isfinite(theta)), standard
    # One binary, one right-hand side, one solver: the same numbers.
    assert np.array_equal(smooth["fmi2"], smooth["fmi3"])


def test_the_smooth_input_run_agrees_with_the_co_simulation_plant(smooth):
    # The Co-Simulation plant holds each input over its 2 ms step; held at the sample in the
    # middle of the step, the input has the interpolated one's mean over every step.
    mid = np.array(list(zip(GRID[:-1], [u(t + H / 2) for t in GRID[:-1]])),
                   dtype=[("time", np.float64), ("u", np.float64)])
    held = np.array(list(zip(np.repeat(mid["time"], 2)[1:], np.repeat(mid["u"], 2)[:-1])),
                    dtype=mid.dtype)
    cs = simulate_fmu(fmu_path("hydraulic_servo.fmu"), stop_time=T_END, output_interval=H,
                      input=held, output=["theta"])
    t = cs["time"]
    last = np.append(t[1:] != t[:-1], True)
    cs = cs[last]
    err = np.abs(cs["theta"][: len(GRID)] - smooth["fmi2"])
    print(f"max |theta_ME(interpolated) - theta_CS(midpoint hold)| = {err.max():.3g} rad")
    assert err.max() <= 1e-5, err.max()



def test_an_input_held_between_root_function_calls_is_what_stops_cvode():
    # The same loop with u set only where fmpy and fmusim set it: CVode gives up at t = 0.2 s,
    # as it does in them.
    with pytest.raises(RuntimeError, match="mxstep") as failure:
        run(PLANTS["fmi2"](), input_at_every_evaluation=False)
    t = float(str(failure.value).split("At t = ")[1].split(",")[0])
    assert 0.15 < t < 0.3, t
