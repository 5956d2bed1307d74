"""Bad input through fmpy: every parameter check of every FMU gives fmi2Error with a message that
names the parameter, its value and the allowed range; non-finite inputs are refused with a
message, and the FMU goes on with its last finite values."""
import math
import re

import pytest

from test_fmi_calls import Captured, slave

CONTROLLER_BAD = [
    ("lambda_d", 0.0), ("lambda_d", -10.0), ("r", 0.0), ("r", 1.01), ("r", 1.5), ("delta", 0.0),
    ("eps_c", 0.0), ("eps_0", 0.0), ("J1", 0.0), ("J1", -3.47), ("D1", -1.0), ("Ts", 0.0),
    ("Ts", -0.002), ("u_max", 0.0), ("beta", 0.0), ("D1_retract", -1.0),
]
PLANT_BAD = [
    ("d_bore", 0.0), ("d_rod", 0.05), ("stroke", -0.2), ("V01", 0.0), ("V02", -1e-5),
    ("beta_e", 0.0), ("R", 0.0), ("m_piston", 0.0), ("x_p0", 0.3), ("x_p0", -0.01),
]
AMPLIFIER_BAD = [
    ("gain", -0.08), ("i_max", 0.0), ("i_jump", 0.8), ("i_jump", -0.01), ("u_threshold", -0.1),
    ("slew_rate", -1.0), ("dither_amplitude", 0.9), ("dither_frequency", 0.0),
]


def initialize_with(name, var, value):
    """Sets `var` before initialization; returns (raised_at, captured messages)."""
    cap = Captured()
    fmu, vrs = slave(name, captured=cap)
    fmu.setupExperiment(startTime=0.0)
    raised_at = None
    try:
        fmu.setReal([vrs[var]], [value])
    except Exception:
        raised_at = "set"
    if raised_at is None:
        fmu.enterInitializationMode()
        try:
            fmu.exitInitializationMode()
        except Exception:
            raised_at = "exit"
    fmu.freeInstance()
    return raised_at, cap


@pytest.mark.parametrize("name,var,value", [("tsmcspo.fmu", v, x) for v, x in CONTROLLER_BAD]
                         + [("hydraulic_servo.fmu", v, x) for v, x in PLANT_BAD]
                         + [("valve_amplifier.fmu", v, x) for v, x in AMPLIFIER_BAD])
def test_a_bad_parameter_is_an_error_that_names_it(name, var, value):
    raised_at, cap = initialize_with(name, var, value)
    assert raised_at is not None, f"{var} = {value} was accepted"
    errors = [m for status, _, m in cap.messages if status == 3]
    assert errors, cap.messages
    text = "\n".join(errors)
    said = re.search(rf"\b{re.escape(var)} = (\S+)", text)
    assert said, f"no '{var} = <value>' in: {text}"
    assert float(said.group(1)) == value, text
    assert "must be" in text or "range" in text, f"no allowed range in: {text}"


@pytest.mark.parametrize("name,var", [("tsmcspo.fmu", "theta"), ("tsmcspo.fmu", "theta_ref"),
                                      ("hydraulic_servo.fmu", "u"), ("hydraulic_servo.fmu", "F_ext"),
                                      ("valve_amplifier.fmu", "u")])
@pytest.mark.parametrize("bad", [math.inf, -math.inf])
def test_an_infinite_input_is_refused_and_the_fmu_goes_on(name, var, bad):
    cap = Captured()
    fmu, vrs = slave(name, captured=cap)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.002)
    with pytest.raises(Exception):
        fmu.setReal([vrs[var]], [bad])
    assert any(var in m and "not a finite number" in m for _, _, m in cap.messages), cap.messages
    # The refused value was not stored: the next step runs and every output stays finite.
    fmu.doStep(currentCommunicationPoint=0.002, communicationStepSize=0.002)
    outputs = [v for v, vr in vrs.items() if v in ("u", "theta", "omega", "p1", "p2", "psi_hat", "i_a", "i_b", "u_ramped")]
    assert all(math.isfinite(x) for x in fmu.getReal([vrs[v] for v in outputs]))
    fmu.freeInstance()
