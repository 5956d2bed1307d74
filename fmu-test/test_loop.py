"""The closed loop in fmpy: an FMU2Slave script loop against the native master (to 1e-9), the
SSP of `cargo xtask fmu` in fmpy.ssp against the script loop, and the paper's result targets.

fmpy.ssp (0.3.x) workarounds, see docs/loop.md:
- `simulate_ssp` ignores the SSD's ParameterBindings (one on each component, named without the
  component prefix, where OSP libcosim and Ecos apply them): the test reads them back with
  `read_ssd`, prefixes each name with its component and hands them to
  `simulate_ssp(parameter_set=...)`;
- it starts every connector at 0 instead of the FMUs' initial outputs, and steps the
  components in parallel (Jacobi: each FMU sees the others' outputs of the previous step, so
  the plant gets u one step late) with t accumulated as `time += step_size`; the script loop
  it is compared with (`jacobi_loop`) makes the same calls. With the reduced plant starting at
  0, "connectors at 0" is only the first step's u = 0.
"""
import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd

from loop_helpers import (SSP_CONTROLLER, SSP_PLANT, Slave, fmu_path, metrics, native_identify, native_run,
                          script_loop, section4, section5, theta_start)

SSP = "hydraulic_servo_tsmcspo.ssp"


def max_diff(a, b, names):
    return max(np.max(np.abs(a[n] - b[n])) for n in names)


@pytest.mark.parametrize("law", ["SMC", "TSMCSPO"])
def test_script_loop_matches_native_master(law):
    native = native_run("--section", "4", "--law", law)
    script = script_loop(section4(law))
    assert len(native["t"]) == len(script["t"])
    d = max_diff(native, script, ["theta", "omega", "u", "theta_d", "psi_hat", "s_hat"])
    assert d <= 1e-9, d


def test_script_loop_matches_native_master_nonlinear():
    j1, d1 = 2e-3, 8.0
    native = native_run("--section", "5", "--law", "TSMCSPO", "--lambda-d", "10", "--j1", str(j1), "--d1",
                        str(d1), "--t-end", "10")
    script = script_loop(section5("TSMCSPO", 10.0, j1, d1, theta_start()), t_end=10.0)
    d = max_diff(native, script, ["theta", "theta_meas", "u", "theta_d"])
    assert d <= 1e-9, d


def jacobi_loop(params, h, t_end):
    """fmpy.ssp's stepping, call for call: connectors start at 0, both FMUs step with the
    connector values of the previous step, time accumulates."""
    c = Slave("tsmcspo.fmu", SSP_CONTROLLER)
    p = Slave("hydraulic_servo.fmu", SSP_PLANT)
    for s, prefix in [(c, f"{SSP_CONTROLLER}."), (p, f"{SSP_PLANT}.")]:
        s.fmu.setupExperiment(startTime=0.0)
        for name, value in params.items():
            if name.startswith(prefix):
                s.set(name[len(prefix):], value)
        s.fmu.enterInitializationMode()
        s.fmu.exitInitializationMode()
    theta = omega = u = 0.0
    rows = []
    time = 0.0
    while time < t_end:
        c.fmu.setReal([c.vr("theta"), c.vr("omega")], [theta, omega])
        c.fmu.doStep(currentCommunicationPoint=time, communicationStepSize=h)
        u_new, theta_d = c.fmu.getReal([c.vr("u"), c.vr("theta_d")])
        p.fmu.setReal([p.vr("u")], [u])
        p.fmu.doStep(currentCommunicationPoint=time, communicationStepSize=h)
        theta, omega = p.fmu.getReal([p.vr("theta"), p.vr("omega")])
        u = u_new
        rows.append((time, theta, u, theta_d))
        time += h
    c.free()
    p.free()
    a = np.array(rows)
    return {"time": a[:, 0], "theta": a[:, 1], "u": a[:, 2], "theta_d": a[:, 3]}


def test_ssp_in_fmpy_matches_the_script_loop():
    path = fmu_path(SSP)
    ssd = read_ssd(path)  # validates it against fmpy's copy of the SSP 1.0 XSD
    assert not ssd.system.parameterBindings, "no system-level binding: libcosim and Ecos ignore those"
    prefixed = []
    for component in ssd.system.elements:
        for binding in component.parameterBindings:
            for q in binding.parameterValues[0].parameters:
                prefixed.append(Parameter(name=f"{component.name}.{q.name}", type=q.type, value=q.value))
    pset = ParameterSet(name="section4_tsmcspo", parameters=prefixed)
    params = {q.name: q.value for q in pset.parameters}
    assert params == {f"{SSP_CONTROLLER}.controller": "4", f"{SSP_CONTROLLER}.reference": "1",
                      f"{SSP_PLANT}.model": "1"}
    h, t_end = 0.002, 10.0
    r = simulate_ssp(path, stop_time=t_end, step_size=h, parameter_set=pset)
    ref = jacobi_loop(params, h, t_end)
    assert len(r) == len(ref["time"])
    for ssp_name, name in [(f"{SSP_PLANT}.theta", "theta"), (f"{SSP_CONTROLLER}.u", "u"),
                           (f"{SSP_CONTROLLER}.theta_d", "theta_d")]:
        d = np.max(np.abs(r[ssp_name] - ref[name]))
        assert d <= 1e-9, (ssp_name, d)
    # The Jacobi coupling (one step of delay on u) still tracks: within a few times the native
    # master's TSMCSPO error.
    e = np.rad2deg(r[f"{SSP_PLANT}.theta"] - r[f"{SSP_CONTROLLER}.theta_d"])
    assert np.max(np.abs(e[r["time"] >= 1.0])) < 0.05


@pytest.fixture(scope="module")
def section4_runs():
    return {law: script_loop(section4(law)) for law in ["SMC", "SMCSPO", "TSMC", "TSMCSPO"]}


def test_section4_targets(section4_runs):
    m = {law: metrics(r["t"], r["e"]) for law, r in section4_runs.items()}
    assert m["TSMCSPO"]["steady_state"] < 1e-4, m
    assert m["SMCSPO"]["steady_state"] < 1e-4, m
    assert 4.0 * m["TSMCSPO"]["max_error"] <= m["SMCSPO"]["max_error"], m
    assert abs(m["SMC"]["steady_state"] / 0.0432 - 1.0) <= 0.10, m
    for law, paper in [("SMC", 0.134), ("SMCSPO", 0.0372), ("TSMCSPO", 0.0042)]:
        assert paper / 2 <= m[law]["max_error"] <= paper * 2, (law, m[law])


def test_nonlinear_targets():
    j1, d1 = native_identify()
    th0 = theta_start()
    max_err = {}
    for ld in [10.0, 20.0]:
        for law in ["TSMCSPO", "SMCSPO"]:
            r = script_loop(section5(law, ld, j1, d1, th0))
            assert np.max(np.abs(r["u"])) < 10.0, (law, ld)
            if law == "TSMCSPO" and ld == 10.0:
                whole = metrics(r["t"], r["e"], t_from=0.0)
                assert whole["max_error"] <= 0.1, whole
                assert whole["steady_state"] <= 0.018, whole
            max_err[(law, ld)] = metrics(r["t"], r["e"])["max_error"]
    for ld in [10.0, 20.0]:
        assert max_err[("TSMCSPO", ld)] < max_err[("SMCSPO", ld)], max_err
