"""The vendor-style system fixtures of fmu-test/vendor_plants/ (pythonfmu, not this project's
layer) behave as their docstrings say, in fmpy: the two-coil valve's spool and orifice flows,
the cylinder's pressures and motion, the axis' analytic linearisation (hydraulics.linearization),
the valve + cylinder pair coupled by hand against the axis as one FMU, the motor's two halves,
and the nested SSP's wiring, units and bindings. The native master's tests on them live beside
master/tests/vendor_plants.rs."""
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.ssd import read_ssd, read_ssv
from fmpy.validation import validate_fmu

HERE = Path(__file__).parent / "vendor_plants"
sys.path.insert(0, str(HERE))
import build  # noqa: E402
import hydraulics  # noqa: E402

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
# The controller-side mapping the docstrings' numbers assume: 80 mA/V, 2 rad/m.
K_I, K_THETA = 80.0, 2.0


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("vendor-systems")
    fmus = {s[:-3]: build.build_fmu(s, out / "fmus")
            for s in ("TwoCoilValve.py", "LoadCylinder.py", "ValveCylinderAxis.py", "CoilStimulus.py",
                      "MotorElectrical.py", "MotorMechanical.py", "LoadTorque.py")}
    systems = {name: build.build_system(name, out) for name in build.SYSTEMS}
    return fmus, systems


class Slave:
    """One FMU as a Co-Simulation slave, addressed by variable name."""

    def __init__(self, fmu, name, params=None, inputs=None):
        md = read_model_description(fmu)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.start = {v.name: float(v.start) for v in md.modelVariables if v.start is not None}
        self.unit = {v.name: v.unit for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), instanceName=name,
                             modelIdentifier=md.coSimulation.modelIdentifier)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for k, v in {**(params or {}), **(inputs or {})}.items():
            self.set(k, v)
        self.fmu.exitInitializationMode()
        self.t = 0.0

    def set(self, name, value):
        self.fmu.setReal([self.vr[name]], [float(value)])

    def get(self, name):
        return self.fmu.getReal([self.vr[name]])[0]

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def axis_values(slave):
    """The axis' parameters from a slave's start values, SI, as hydraulics.linearization takes them."""
    s = slave.start
    return dict(i_nom=s["i_nom"], q_nom=s["q_nom"] * hydraulics.LITRE_PER_MINUTE,
                dp_nom=s["dp_nom"] * hydraulics.BAR, p_s=s["p_s"] * hydraulics.BAR,
                p_t=s["p_t"] * hydraulics.BAR, area=s["area"],
                c_leak=s["c_leak"] * hydraulics.LITRE_PER_MINUTE / hydraulics.BAR,
                mass=s["mass"], damping=s["damping"])


def test_every_fixture_is_valid_and_declares_its_units(built):
    fmus, systems = built
    for name, fmu in fmus.items():
        assert validate_fmu(str(fmu)) == [], name
        md = read_model_description(str(fmu), validate=True)
        defined = {u.name for u in md.unitDefinitions}
        assert all(v.unit in defined for v in md.modelVariables if v.type == "Real"), name
    md = {v.name: v for v in read_model_description(str(fmus["TwoCoilValve"])).modelVariables}
    assert [md[n].unit for n in ("i_a", "i_b", "p_a", "q_a")] == ["mA", "mA", "bar", "l/min"]
    for folder, archive in systems.values():
        read_ssd(str(archive), validate=True)  # the SSP 1.0 schema
        for ssv in (folder / "resources").glob("*.ssv"):
            read_ssv(str(ssv), validate=True)


def test_valve_spool_lag_and_orifice_flows(built):
    fmus, _ = built
    v = Slave(str(fmus["TwoCoilValve"]), "valve", params={"tau_spool": 5e-4})
    kv = 24.0 / math.sqrt(50.0 * hydraulics.BAR)  # l/min per sqrt(Pa) at full spool
    v.set("i_a", 400.0)
    v.step(5e-4)  # one time constant: 1 - 1/e of the way to 0.5
    assert math.isclose(v.get("spool"), 0.5 * (1.0 - math.exp(-1.0)), rel_tol=1e-12)
    v.step(0.02)
    assert math.isclose(v.get("spool"), 0.5, rel_tol=1e-12)
    # P->A and B->T at 50 bar each: q_nom·y, regularisation (0.5 bar) below 3e-5 relative.
    assert math.isclose(v.get("q_a"), 12.0, rel_tol=3e-5)
    assert math.isclose(v.get("q_b"), -12.0, rel_tol=3e-5)
    # The flows follow the pressures without a step (direct feedthrough), with the root law.
    v.set("p_a", 75.0)
    assert math.isclose(v.get("q_a"), 0.5 * kv * math.sqrt(25.0 * hydraulics.BAR), rel_tol=3e-4)
    # Near zero pressure drop: finite slope, continuous sign change (regularised).
    flows = []
    for p in (99.9, 100.0, 100.1):
        v.set("p_a", p)
        flows.append(v.get("q_a"))
    assert flows[0] > 0.0 and flows[1] == 0.0 and flows[2] < 0.0
    assert math.isclose(flows[0], -flows[2], rel_tol=1e-12)
    slope = 0.5 * kv / math.sqrt(0.5 * hydraulics.BAR) * 0.1 * hydraulics.BAR  # laminar: dp/sqrt(dp_reg)
    assert math.isclose(flows[0], slope, rel_tol=0.05)
    # Coil B reverses: A->T and P->B; both coils on: the difference counts.
    v.set("p_a", 50.0)
    v.set("i_a", 0.0)
    v.set("i_b", 800.0)
    v.step(0.02)
    assert math.isclose(v.get("spool"), -1.0, rel_tol=1e-12)
    assert math.isclose(v.get("q_a"), -24.0, rel_tol=3e-5) and math.isclose(v.get("q_b"), 24.0, rel_tol=3e-5)
    v.set("i_a", 600.0)
    v.step(0.02)
    assert math.isclose(v.get("spool"), -0.25, rel_tol=1e-9)
    v.free()


def test_cylinder_moves_at_the_bleed_balanced_velocity(built):
    fmus, _ = built
    params = {"mass": 100.0, "damping": 400.0}
    c = Slave(str(fmus["LoadCylinder"]), "cylinder", params=params)
    assert (c.get("x"), c.get("v"), c.get("p_a"), c.get("p_b")) == (0.05, 0.0, 50.0, 50.0)
    q = 6.0  # l/min in at A, out at B
    c.set("q_a", q)
    c.set("q_b", -q)
    for _ in range(250):  # 0.5 s, ten lags of 50 ms
        c.step(0.002)
    a, cl = 1e-3, 3.75 * hydraulics.LITRE_PER_MINUTE / hydraulics.BAR
    v_ss = q * hydraulics.LITRE_PER_MINUTE * a / (a * a + cl * 400.0)
    assert math.isclose(c.get("v"), v_ss, rel_tol=1e-4)
    # The load pressure balances the damping: A·p_L = c·v.
    p_l = (c.get("p_a") - c.get("p_b")) * hydraulics.BAR
    assert math.isclose(a * p_l, 400.0 * v_ss, rel_tol=1e-3)
    c.free()


def test_axis_linearises_to_the_docstring_j1_d1(built):
    fmus, _ = built
    axis = Slave(str(fmus["ValveCylinderAxis"]), "axis")
    j1, d1 = hydraulics.linearization(**axis_values(axis), k_i=K_I, k_theta=K_THETA)
    assert math.isclose(j1, 0.78125, rel_tol=1e-12) and math.isclose(d1, 15.625, rel_tol=1e-12)
    u, h = 2.5, 0.001  # V: 200 mA on coil A, a quarter of the spool
    axis.set("i_a", K_I * u)
    t, v = [], []
    for _ in range(400):
        axis.step(h)
        t.append(axis.t)
        v.append(axis.get("v"))
    omega = K_THETA * np.array(v)
    # Steady state: D1·θ̇ = u.
    # (0.2 % below: the load pressure c·v/A takes a little of the metering edges' drop.)
    assert math.isclose(omega[-1], u / d1, rel_tol=5e-3), (omega[-1], u / d1)
    # The lag J1/D1 (63 % rise), lengthened by the spool and pressure lags (about 1.3 %).
    t63 = np.interp(1.0 - math.exp(-1.0), omega / omega[-1], t)
    assert 1.0 <= t63 / (j1 / d1) <= 1.03, t63
    axis.free()


def run_pair(fmus, h, stop, current):
    """The valve and cylinder FMUs coupled by hand, Gauss-Seidel valve then cylinder, at step h."""
    valve = Slave(str(fmus["TwoCoilValve"]), "valve", params={"tau_spool": 5e-4})
    cyl = Slave(str(fmus["LoadCylinder"]), "cylinder", params={"mass": 100.0, "damping": 400.0})
    xs = []
    for k in range(round(stop / h)):
        i = current(k * h)
        valve.set("i_a", max(i, 0.0))
        valve.set("i_b", max(-i, 0.0))
        valve.set("p_a", cyl.get("p_a"))
        valve.set("p_b", cyl.get("p_b"))
        q_a, q_b = valve.get("q_a"), valve.get("q_b")
        valve.step(h)
        cyl.set("q_a", q_a)
        cyl.set("q_b", q_b)
        cyl.step(h)
        xs.append(cyl.get("x"))
    valve.free()
    cyl.free()
    return np.array(xs)


def test_valve_and_cylinder_coupled_follow_the_axis_as_one_fmu(built):
    fmus, _ = built
    h, stop = 0.001, 1.0

    def current(t):
        return 300.0 * math.sin(2.0 * math.pi * 1.5 * t)

    pair = run_pair(fmus, h, stop, current)
    axis = Slave(str(fmus["ValveCylinderAxis"]), "axis")
    one = []
    for k in range(round(stop / h)):
        i = current(k * h)
        axis.set("i_a", max(i, 0.0))
        axis.set("i_b", max(-i, 0.0))
        axis.step(h)
        one.append(axis.get("x"))
    axis.free()
    one = np.array(one)
    travel = one.max() - one.min()
    assert travel > 0.02
    # Coupled at 1 ms with the flows held over the step: within 1 % of the travel.
    assert np.max(np.abs(pair - one)) < 0.01 * travel, np.max(np.abs(pair - one)) / travel


def test_motor_halves_coupled_are_the_docstring_motor(built):
    fmus, _ = built
    el = Slave(str(fmus["MotorElectrical"]), "electrical")
    me = Slave(str(fmus["MotorMechanical"]), "mechanical")
    r, k, j, b = el.start["R"], el.start["k_m"], me.start["J"], me.start["b"]
    j1, d1 = j * r / k, b * r / k + k
    assert math.isclose(j1, 0.2) and math.isclose(d1, 0.54)
    u, h = 1.0, 0.001
    t, w = [], []
    for _ in range(3000):
        el.set("voltage", u)
        el.set("speed", me.get("speed"))
        el.step(h)
        me.set("torque", el.get("torque"))
        me.step(h)
        t.append(me.t)
        w.append(me.get("speed"))
    w = np.array(w)
    assert math.isclose(w[-1], u / d1, rel_tol=1e-3)
    t63 = np.interp(1.0 - math.exp(-1.0), w / w[-1], t)
    assert math.isclose(t63, j1 / d1, rel_tol=0.01), (t63, j1 / d1)
    assert math.isclose(me.get("angle"), np.sum(w) * h, rel_tol=0.01)
    el.free()
    me.free()


def parameters(set_element, prefix=""):
    return {prefix + p.get("name"): (float(p.find("ssv:Real", NS).get("value")), p.find("ssv:Real", NS).get("unit"))
            for p in set_element.iterfind("ssv:Parameters/ssv:Parameter", NS)}


def test_the_nested_system_is_the_axis_with_its_bindings(built):
    """The bench's SSD: the inner system's connectors and connections, the stimulus into the
    command connectors, one connection written end to start, units defined, and its bindings
    (inline and the .ssv with prefix) turn the FMUs' generic defaults into exactly the
    ValveCylinderAxis values, so hydraulics.linearization holds for the system."""
    fmus, systems = built
    folder, _ = systems["valve_cylinder"]
    root = ET.parse(folder / "SystemStructure.ssd").getroot()
    bench = root.find("ssd:System", NS)
    axis = bench.find("ssd:Elements/ssd:System", NS)
    assert axis.get("name") == "axis"
    conns = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in bench.iterfind("ssd:Connections/ssd:Connection", NS)}
    assert ("stimulus", "i_a", "axis", "coil_a") in conns and ("stimulus", "i_b", "axis", "coil_b") in conns
    assert (None, "velocity", "axis", "v") in conns  # end to start
    inner = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in axis.iterfind("ssd:Connections/ssd:Connection", NS)}
    assert (None, "coil_a", "valve", "i_a") in inner and ("cylinder", "x", None, "x") in inner
    assert ("cylinder", "p_a", "valve", "p_a") in inner and ("valve", "q_a", "cylinder", "q_a") in inner
    units = {u.get("name"): u.find("ssc:BaseUnit", NS) for u in root.iterfind("ssd:Units/ssc:Unit", NS)}
    used = {r.get("unit") for r in root.iter(f"{{{NS['ssc']}}}Real")}
    assert used <= set(units), used - set(units)
    assert float(units["mm"].get("factor")) == 1e-3 and float(units["bar"].get("factor")) == 1e5
    # Bindings: the bench's .ssv with its prefix, the bench's inline set, the axis' inline set.
    bound = {}
    for binding in bench.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
        if binding.get("source"):
            ssv = ET.parse(folder / binding.get("source")).getroot()
            bound.update(parameters(ssv, binding.get("prefix", "")))
        else:
            bound.update(parameters(binding.find("ssd:ParameterValues/ssv:ParameterSet", NS)))
    for binding in axis.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
        bound.update(parameters(binding.find("ssd:ParameterValues/ssv:ParameterSet", NS), "axis."))
    valve = Slave(str(fmus["TwoCoilValve"]), "valve")
    cyl = Slave(str(fmus["LoadCylinder"]), "cylinder")
    one = Slave(str(fmus["ValveCylinderAxis"]), "axis")
    effective = {**{f"axis.valve.{k}": v for k, v in valve.start.items()},
                 **{f"axis.cylinder.{k}": v for k, v in cyl.start.items()}}
    changed = 0
    for name, (value, unit) in bound.items():
        element, _, variable = name.rpartition(".")
        slave = {"axis.valve": valve, "axis.cylinder": cyl, "stimulus": None}[element]
        if slave is not None:
            assert slave.unit[variable] == unit, name
            changed += effective[name] != value
            effective[name] = value
    assert changed >= 3  # the bindings matter: the FMUs' own defaults are not the axis'
    for name, value in one.start.items():
        for element in ("axis.valve.", "axis.cylinder."):
            if element + name in effective and name not in ("p_a", "p_b"):
                assert effective[element + name] == value, (element + name, effective[element + name], value)
    for s in (valve, cyl, one):
        s.free()


def test_loaded_motor_needs_half_its_range_to_hold(built):
    """loaded_motor's bench: 3 N·m on the motor (J bound to 0.005 kg·m²) is held by
    R·τ/k_m = 12 V, half of the electrical FMU's ±24 V; at 0 V the load turns it backwards at
    12 V / D1. What a master gets from the SSD's bindings is set by hand here."""
    fmus, systems = built
    folder, _ = systems["loaded_motor"]
    root = ET.parse(folder / "SystemStructure.ssd").getroot()
    bound = {p.get("name"): float(p.find("ssv:Real", NS).get("value"))
             for p in root.iter(f"{{{NS['ssv']}}}Parameter")}
    assert bound == {"load.torque": 3.0, "mechanical.J": 0.005}
    md = {v.name: v for v in read_model_description(str(fmus["MotorElectrical"])).modelVariables}
    assert (float(md["voltage"].min), float(md["voltage"].max)) == (-24.0, 24.0)

    def run(u, h=0.001, n=1000):
        load = Slave(str(fmus["LoadTorque"]), "load", params={"torque": bound["load.torque"]})
        el = Slave(str(fmus["MotorElectrical"]), "electrical")
        me = Slave(str(fmus["MotorMechanical"]), "mechanical", params={"J": bound["mechanical.J"]})
        r, k, b = el.start["R"], el.start["k_m"], me.start["b"]
        for _ in range(n):
            el.set("voltage", u)
            el.set("speed", me.get("speed"))
            el.step(h)
            me.set("torque", el.get("torque"))
            me.set("load_torque", load.get("tau"))
            load.step(h)
            me.step(h)
        w = me.get("speed")
        for s in (load, el, me):
            s.free()
        return w, r * bound["load.torque"] / k, b * r / k + k

    w, hold, d1 = run(12.0)
    assert hold == 12.0
    # The current builds up over L/R = 1 ms, so the shaft sags for a moment and stays near rest.
    assert abs(w) < 0.05, w
    w, _, _ = run(0.0)
    assert math.isclose(w, -hold / d1, rel_tol=1e-3), (w, -hold / d1)


def test_resonant_axis_has_a_lightly_damped_mode_near_12_hz(built):
    """resonant_axis' cylinder.ssv (1000 kg, 1000 N·s/m, 0.2 l of hose a side, a 0.01 l/(min·bar)
    bleed) on the oil column: at mid-stroke the spool's small step rings at
    sqrt(2·β·A²/((V0 + A·L/2)·m)) = 11.6 Hz, lightly damped (ζ < 0.15 from two successive
    peaks)."""
    fmus, systems = built
    folder, _ = systems["resonant_axis"]
    ssv = ET.parse(folder / "resources" / "cylinder.ssv").getroot()
    params = {p.get("name"): float(p.find("ssv:Real", NS).get("value"))
              for p in ssv.iterfind("ssv:Parameters/ssv:Parameter", NS)}
    params["x_start"] = 0.25  # mid-stroke: both chambers V0 + A·L/2
    valve = Slave(str(fmus["TwoCoilValve"]), "valve", params={"tau_spool": 5e-4})
    cyl = Slave(str(fmus["LoadCylinder"]), "cylinder", params=params)
    s = cyl.start
    beta, area = s["beta"] * hydraulics.BAR, s["area"]
    omega = math.sqrt(2.0 * beta * area**2 / ((params["V0"] + area * 0.25) * params["mass"]))
    assert math.isclose(omega / (2.0 * math.pi), 11.6, rel_tol=0.01)
    h, v = 1e-4, []
    for _ in range(6000):  # 0.6 s: 7 periods
        valve.set("i_a", 40.0)  # 5 % of the spool
        valve.set("p_a", cyl.get("p_a"))
        valve.set("p_b", cyl.get("p_b"))
        q_a, q_b = valve.get("q_a"), valve.get("q_b")
        valve.step(h)
        cyl.set("q_a", q_a)
        cyl.set("q_b", q_b)
        cyl.step(h)
        v.append(cyl.get("v"))
    valve.free()
    cyl.free()
    d = np.array(v) - v[-1]
    crossings = np.where(np.diff(np.sign(d)) != 0)[0]
    period = 2.0 * np.mean(np.diff(crossings[:8])) * h
    assert math.isclose(1.0 / period, omega / (2.0 * math.pi), rel_tol=0.1), 1.0 / period
    peaks = [np.abs(d[a:b]).max() for a, b in zip(crossings[:3], crossings[1:4])]
    zeta = math.log(peaks[0] / peaks[2]) / (2.0 * math.pi)
    assert 0.0 < zeta < 0.15, zeta
