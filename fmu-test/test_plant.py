"""The plant FMU alone in fmpy's simulate_fmu with an input signal."""
import numpy as np
from fmpy import simulate_fmu

from loop_helpers import fmu_path


def reduced_step_response(t, J=3.47, D=45.35, h=1.0, u=1.0):
    """J θ'' + D θ' + h θ = u from rest (two real roots)."""
    disc = np.sqrt(D * D - 4 * J * h)
    s1, s2 = (-D + disc) / (2 * J), (-D - disc) / (2 * J)
    th_ss = u / h
    # θ = θss + A e^{s1 t} + B e^{s2 t}, θ(0) = θ'(0) = 0
    a = th_ss * s2 / (s1 - s2)
    b = -th_ss - a
    return th_ss + a * np.exp(s1 * t) + b * np.exp(s2 * t)


def test_reduced_plant_follows_its_ode():
    signal = np.array([(0.0, 1.0), (10.0, 1.0)], dtype=[("time", np.float64), ("u", np.float64)])
    r = simulate_fmu(fmu_path("hydraulic_servo.fmu"), start_values={"model": 1, "encoder_resolution": 0.0},
                     input=signal, stop_time=10.0, output_interval=0.002, output=["theta", "omega"])
    exact = reduced_step_response(r["time"])
    assert np.max(np.abs(r["theta"] - exact)) < 1e-6, np.max(np.abs(r["theta"] - exact))


def test_nonlinear_plant_moves_with_the_valve():
    t = np.arange(0.0, 4.0 + 1e-9, 0.002)
    signal = np.array(list(zip(t, 0.5 * np.sin(2 * np.pi * 0.5 * t))), dtype=[("time", np.float64), ("u", np.float64)])
    r = simulate_fmu(fmu_path("hydraulic_servo.fmu"), start_values={"model": 2}, input=signal, stop_time=4.0,
                     output_interval=0.002, output=["theta", "omega", "theta_meas", "p1", "p2"])
    for name in ["theta", "omega", "p1", "p2"]:
        assert np.all(np.isfinite(r[name])), name
    # velocity follows the valve: omega ~ u / D1 with D1 of order 8 V.s/rad
    u = np.interp(r["time"], t, 0.5 * np.sin(2 * np.pi * 0.5 * t))
    m = np.abs(u) > 0.25
    ratio = u[m] / r["omega"][m]
    assert np.all(ratio > 3.0) and np.all(ratio < 20.0), (ratio.min(), ratio.max())
    # the encoder quantizes to 0.018 deg
    q = np.deg2rad(0.018)
    assert np.max(np.abs(r["theta_meas"] - r["theta"])) <= q
