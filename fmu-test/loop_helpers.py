"""Helpers of the closed-loop tests: the packed FMUs, the native master, an fmpy
script loop with the native master's coupling, and the Table 2 metrics (master/src/closed_loop/metrics.rs).
"""
import csv
import os
import re
import shutil
import subprocess
import tempfile
from xml.etree import ElementTree

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The components of the shipped loops (xtask/src/ssp.rs: CONTROLLER, PLANT).
SSP_CONTROLLER = "tsmcspo"
SSP_PLANT = "servo"
DEG = 180.0 / np.pi
_packed = False


def target_dir():
    return os.environ.get("CARGO_TARGET_DIR") or os.path.join(ROOT, "target")


def fmu_path(name):
    """target/fmu/<name>, packed once per session with `cargo xtask fmu`."""
    global _packed
    if not _packed:
        subprocess.run(["cargo", "run", "--quiet", "-p", "xtask", "--", "fmu"], cwd=ROOT, check=True)
        _packed = True
    path = os.path.join(target_dir(), "fmu", name)
    assert os.path.exists(path), path
    return path


def native(*args):
    """Runs the native master (`cargo run --release -p closed-loop -- ARGS`); returns stdout."""
    fmu_path("tsmcspo.fmu")
    r = subprocess.run(["cargo", "run", "--quiet", "--release", "-p", "closed-loop", "--"] + list(args),
                       cwd=ROOT, check=True, capture_output=True, text=True)
    return r.stdout


def native_run(*args):
    """One loop in the native master, its CSV as a dict of arrays."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "run.csv")
        native("run", "--out", out, *args)
        return read_csv(out)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}


def native_identify(model=2):
    """J1, D1 as the native master's `identify` gives them for the packed plant FMU."""
    out = native("identify", "--plant", fmu_path("hydraulic_servo.fmu"), "--model", str(model))
    m = re.search(r"controller parameters: J1 = (\S+), D1 = (\S+)", out)
    assert m, out
    return float(m.group(1)), float(m.group(2))


def theta_start():
    s = Slave("hydraulic_servo.fmu", "ts")
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    v = s.get("theta_start")
    s.free()
    return v


class Slave:
    """An FMU2Slave of a packed FMU with variables by name."""

    def __init__(self, name, instance_name):
        path = fmu_path(name)
        self.md = read_model_description(path)
        self.unzip = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        kwargs = dict(guid=self.md.guid, unzipDirectory=self.unzip,
                      modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=instance_name)
        self.fmu = FMU2Slave(**kwargs)
        self.fmu.instantiate()

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, name, value):
        v = self.vars[name]
        if v.type in ("Integer", "Enumeration", "Int32", "Int64"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        else:
            self.fmu.setReal([v.valueReference], [float(value)])

    def get(self, name):
        return self.fmu.getReal([self.vr(name)])[0]

    def free(self):
        try:
            self.fmu.terminate()
        except Exception:
            pass
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip, ignore_errors=True)


def selector(name, xml=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "modelDescription",
                                     "modelDescription.xml")):
    """The values of a selector of the controller (an Integer parameter whose description names
    them, "control law: 1 SMC, 2 SMCSPO, ..."), from its (reviewed) modelDescription.xml, checked
    against its min and max: the variable table's values, never repeated here."""
    for v in ElementTree.parse(xml).getroot().iter("ScalarVariable"):
        if v.get("name") == name:
            integer = v.find("Integer")
            named = v.get("description").rsplit(": ", 1)[1].split(", ")
            values = {item.split(" ", 1)[1]: int(item.split(" ", 1)[0]) for item in named}
            assert (min(values.values()), max(values.values())) == \
                   (int(integer.get("min")), int(integer.get("max"))), name
            return values
    raise KeyError(f"no variable {name} in {xml}")


LAWS = selector("controller")
COLUMNS = ["t", "theta_d", "omega_d", "theta", "theta_meas", "omega", "u", "theta_hat", "omega_hat",
           "psi_hat", "s_hat", "e"]


def section4(law):
    return {"controller": {"controller": LAWS[law], "reference": 1}, "plant": {"model": 1}, "encoder": False}


def section5(law, lambda_d, j1, d1, th0):
    return {"controller": {"controller": LAWS[law], "reference": 1, "theta_d0": th0, "lambda_d": lambda_d,
                           "u_max": 10.0, "switching": 2, "eps_c": 0.2, "gamma": 1.0, "J1": j1, "D1": d1},
            "plant": {"model": 2}, "encoder": True}


def script_loop(cfg, h=0.002, t_end=40.0, slave=None):
    """The loop of INTERFACE.md in fmpy, call for call as the native master makes it
    (master/src/coupling.rs): plant initialized first, its outputs set as the controller's
    inputs in initialization mode; then at t_k = k*h: plant outputs -> controller inputs,
    controller doStep, u -> plant, plant doStep. `slave` builds each FMU's slave (default
    `Slave`, FMI 2.0)."""
    slave = slave or Slave
    c = slave("tsmcspo.fmu", "controller")
    p = slave("hydraulic_servo.fmu", "plant")
    try:
        for k, v in cfg["controller"].items():
            c.set(k, v)
        for k, v in cfg["plant"].items():
            p.set(k, v)
        c.fmu.setupExperiment(startTime=0.0, stopTime=t_end)
        p.fmu.setupExperiment(startTime=0.0, stopTime=t_end)
        p_out = [p.vr("theta"), p.vr("theta_meas"), p.vr("omega")]
        c_in = [c.vr("theta"), c.vr("omega")]
        c_out = [c.vr(n) for n in ["u", "theta_d", "omega_d", "theta_hat", "omega_hat", "psi_hat", "s_hat"]]
        p_u = [p.vr("u")]
        enc = cfg.get("encoder", False)
        p.fmu.enterInitializationMode()
        p.fmu.exitInitializationMode()
        y = p.fmu.getReal(p_out)
        c.fmu.enterInitializationMode()
        c.fmu.setReal(c_in, [y[1] if enc else y[0], y[2]])
        c.fmu.exitInitializationMode()
        n = int(round(t_end / h))
        rows = np.empty((n, len(COLUMNS)))
        for k in range(n):
            t = k * h
            y = p.fmu.getReal(p_out)
            c.fmu.setReal(c_in, [y[1] if enc else y[0], y[2]])
            c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            o = c.fmu.getReal(c_out)
            p.fmu.setReal(p_u, o[:1])
            p.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            rows[k] = [t, o[1], o[2], y[0], y[1], y[2], o[0], o[3], o[4], o[5], o[6], y[0] - o[1]]
    finally:
        c.free()
        p.free()
    return {name: rows[:, i] for i, name in enumerate(COLUMNS)}


def metrics(t, e_rad, t_from=1.0, t_to=25.0):
    """Table 2's figures in degrees and seconds, as master/src/closed_loop/metrics.rs defines them."""
    e = np.asarray(e_rad) * DEG
    t = np.asarray(t)
    h = t[1] - t[0]
    win = (t >= t_from) & (t < t_to)
    i = np.argmax(np.abs(e) * win)
    max_error = abs(e[i]) if win.any() else 0.0
    ss = e[t >= t[-1] - 5.0 + 0.5 * h]
    e_ss = ss.mean()
    after = t >= t_from
    undershoot = max(0.0, np.max(-np.sign(e[i]) * e[after]))
    w = max(1, int(round(0.1 / h)))
    c = np.cumsum(np.concatenate([[0.0], e]))
    idx = np.arange(len(e))
    lo = np.maximum(idx + 1 - w, 0)
    mean = (c[idx + 1] - c[lo]) / (idx + 1 - lo)
    band = max(0.02 * max_error, 1e-4)
    out = after & (np.abs(mean - e_ss) > band)
    settling = t[out][-1] if out.any() else t_from
    return {"max_error": max_error, "t_max_error": t[i], "steady_state": abs(e_ss),
            "undershoot": undershoot, "settling_time": settling}
