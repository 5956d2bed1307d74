"""The plant split at the valve/cylinder seam (hydraulic_servo_valve + hydraulic_servo_cylinder,
the plant's own equations in two FMUs) against the one-FMU plant hydraulic_servo, in fmpy:
the co-simulation coupling error, open loop at 2, 1 and 0.5 ms, and the tracking of the
paper's Figure 6 in the closed loop at 2 ms (controller defaults, TSMCSPO). The coupling is Gauss-Seidel, valve first: the valve gets the
cylinder's pressures of the last communication point, the cylinder the valve's flows of this
one, held over the step.

    .venv/bin/python -m pytest fmu-test/test_split_plant.py -q -s     (prints the numbers)
"""
import math

import numpy as np

from loop_helpers import Slave, fmu_path


def start(slave, params=None):
    for k, v in (params or {}).items():
        slave.set(k, v)
    slave.fmu.setupExperiment(startTime=0.0)
    slave.fmu.enterInitializationMode()
    slave.fmu.exitInitializationMode()
    return slave


class Split:
    """The two halves as one plant: set u, step, read theta."""

    def __init__(self):
        self.valve = start(Slave("hydraulic_servo_valve.fmu", "valve"))
        self.cyl = start(Slave("hydraulic_servo_cylinder.fmu", "cylinder"))

    def step(self, t, h, u):
        self.valve.set("u", u)
        self.valve.set("p1", self.cyl.get("p1"))
        self.valve.set("p2", self.cyl.get("p2"))
        self.valve.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        self.cyl.set("Q1", self.valve.get("Q1"))
        self.cyl.set("Q2", self.valve.get("Q2"))
        self.cyl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def get(self, name):
        return self.cyl.get(name)

    def free(self):
        self.valve.free()
        self.cyl.free()


class One:
    def __init__(self):
        self.plant = start(Slave("hydraulic_servo.fmu", "plant"))

    def step(self, t, h, u):
        self.plant.set("u", u)
        self.plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def get(self, name):
        return self.plant.get(name)

    def free(self):
        self.plant.free()


def command(t):
    """3 V at 1.5 Hz, then a reversal from +6 V to -6 V: the valve fully through the pressures."""
    return 3.0 * math.sin(2.0 * math.pi * 1.5 * t) if t < 1.0 else (6.0 if t < 1.5 else -6.0)


def open_loop(plant, h, stop=2.0):
    theta = []
    try:
        for k in range(round(stop / h)):
            plant.step(k * h, h, command(k * h))
            theta.append(plant.get("theta"))
    finally:
        plant.free()
    return np.array(theta)


def test_split_plant_coupling_error_open_loop_at_2_1_and_half_ms():
    fmu_path("hydraulic_servo_valve.fmu")  # packs every FMU
    errors = {}
    for h in (0.002, 0.001, 0.0005):
        one, split = open_loop(One(), h), open_loop(Split(), h)
        assert np.ptp(one) > 0.3, np.ptp(one)  # the link travels tenths of a radian
        errors[h] = float(np.max(np.abs(split - one)))
    print("\nsplit plant, open loop, max |theta difference| [rad]:",
          ", ".join(f"{h * 1e3:g} ms: {e:.3g}" for h, e in errors.items()))
    # Small against the travel, and first order in the step (the flows are held over it).
    assert errors[0.002] < 1e-3, errors
    assert errors[0.001] < 0.7 * errors[0.002] and errors[0.0005] < 0.7 * errors[0.001], errors


def closed_loop(plant, h=0.002, t_end=25.0):
    """The controller (TSMCSPO, built-in Figure 6 reference) on `plant`, as loop_helpers.script_loop."""
    c = start(Slave("tsmcspo.fmu", "controller"), {"reference": 1})
    theta, error = [], []
    try:
        for k in range(round(t_end / h)):
            t = k * h
            c.set("theta", plant.get("theta"))
            c.set("omega", plant.get("omega"))
            c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            error.append(plant.get("theta") - c.get("theta_d"))
            plant.step(t, h, c.get("u"))
            theta.append(plant.get("theta"))
    finally:
        c.free()
        plant.free()
    return np.array(theta), np.array(error)


def test_split_plant_in_the_figure_6_loop_tracks_as_the_one_fmu_plant():
    one, e_one = closed_loop(One())
    split, e_split = closed_loop(Split())
    t = np.arange(len(one)) * 0.002
    window = (t >= 1.0) & (t < 25.0)
    max_one = float(np.max(np.abs(e_one[window])) * 180 / math.pi)
    max_split = float(np.max(np.abs(e_split[window])) * 180 / math.pi)
    diff = float(np.max(np.abs(split - one)))
    print(f"\nsplit plant, Figure 6 loop at 2 ms: max |theta difference| {diff:.3g} rad; "
          f"max tracking error 1-25 s {max_split:.4g} deg (one FMU {max_one:.4g} deg)")
    assert np.ptp(one) > 0.5
    # In the loop the two trajectories drift apart by more than the open-loop coupling error:
    # the switching law (defaults, not tuned to the nonlinear plant) turns any small difference
    # into a different chattering. What the split must keep is the tracking.
    assert diff < 0.05, diff
    assert max_split <= 1.25 * max_one, (max_split, max_one)
