"""Independent high-accuracy check of the plant FMU `hydraulic_servo`.

The nonlinear model's right-hand side is re-implemented here from `plant/README.md` (section "The
equations"), with the README's default parameters, and integrated with scipy's Radau at rtol 1e-10
and tight per-state absolute tolerances. Both sides see the same zero-order hold: the input u is
sampled at the communication points t_k = k·h (h = 2 ms) and held over [t_k, t_k + h); the
reference integrates step by step over each such interval, exactly like a co-simulation master
drives the FMU (an fmpy `FMU2Slave` loop setting `u` before every `doStep`).

Three cases of 5 s: u = 2 V·sin(2π·2 Hz·t), a 1 V step, and a 1 V/s ramp that drives the piston into
the upper end stop (x = L) at t = 3.69 s (README's table says "≈ 4 s").

The reference is converged far below the 1e-6 rad criterion: Radau at rtol 1e-10 agrees with
Radau at 1e-11 and with DOP853 at rtol 1e-13 (atol/10) to < 1e-13 rad at every communication point
of all three cases, in contact included (checked once, not repeated here to keep the run short).

Accuracy criterion: |θ_FMU − θ_ref| ≤ 1e-6 rad at every communication point away from end-stop
contact. Contact follows the README's end-stop formula: F_stop is non-zero only for x < 0 or x > L.
A communication point counts as "free" only if it lies before the first point at which either
solution (FMU or reference) comes within CONTACT_MARGIN = 1e-4 m (= delta_stop, i.e. 0.5 mrad of θ)
of a stop, i.e. x ≤ margin or x ≥ L − margin; that point and everything after it are excluded (after
a contact the two solutions carry the effect of the non-smooth stop force, so "away from contact"
means before it). Errors in contact are printed and bounded loosely (1e-5 rad), not asserted at 1e-6.

Run with `pytest -s fmu-test/test_plant_accuracy.py` to see the max errors and the wall times.
The FMU is taken from $CARGO_TARGET_DIR/fmu/hydraulic_servo.fmu, or <repo>/target/fmu/ by default
(build it with `cargo xtask fmu`).
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

# Plain imports: a missing package (fmu-test/requirements.txt) must fail, not skip.
import fmpy
import scipy.integrate as scipy_integrate
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parents[1]
H = 0.002  # communication step [s]
N_STEPS = 2500  # 5 s
TOL_THETA = 1e-6  # rad, the accuracy the plant promises
TOL_CONTACT = 1e-5  # rad, loose bound while on the stop (not the accuracy criterion)
RTOL = 1e-10
CONTACT_MARGIN = 1e-4  # m


def fmu_path() -> Path:
    target = os.environ.get("CARGO_TARGET_DIR")
    base = Path(target) if target else REPO / "target"
    if not base.is_absolute():
        base = REPO / base
    return base / "fmu" / "hydraulic_servo.fmu"


# --------------------------------------------------------------------------------------------
# The model of plant/README.md ("The equations (exactly as implemented ...)"), defaults from its
# parameter table.
# --------------------------------------------------------------------------------------------

README_DEFAULTS = dict(
    theta_start=0.0,
    d_bore=0.04,
    d_rod=0.02,
    stroke=0.2,
    V01=4e-5,
    V02=4e-5,
    R=0.2,
    x_p0=0.02,
    Ps=20e6,
    Pt=0.0,
    beta_e=1e9,
    Ct=2e-13,
    Q_nom=10.0 / 60000.0,  # 10 l/min
    dp_nom=35e5,
    u_nom=10.0,
    u_sat=10.0,
    tau_v=0.0,
    dp_reg=1e5,
    b=2000.0,
    m_piston=3.0,
    J_link=6.0,
    m_load=20.0,
    r_load=0.45,
    g=9.81,
    k_stop=1e8,
    d_stop=2e5,
    delta_stop=1e-4,
    p_vap=-0.95e5,
    p_cav=0.5e5,
)


class Plant:
    """Right-hand side and analytic Jacobian of the nonlinear model, state y = [x, v, P1, P2, xv]."""

    def __init__(self, **kw):
        p = dict(README_DEFAULTS)
        p.update(kw)
        self.p = p
        self.A1 = math.pi / 4 * p["d_bore"] ** 2
        self.A2 = math.pi / 4 * (p["d_bore"] ** 2 - p["d_rod"] ** 2)
        self.kv = p["Q_nom"] / (p["u_nom"] * math.sqrt(p["dp_nom"]))
        self.m_eq = p["m_piston"] + p["J_link"] / p["R"] ** 2
        self.Fg0 = p["m_load"] * p["g"] * p["r_load"] / p["R"]
        self.L = p["stroke"]
        self.r2 = p["dp_reg"] ** 2

    # eq. 25
    def theta(self, x):
        return (x - self.p["x_p0"]) / self.p["R"]

    def x_of_theta(self, theta):
        return self.p["x_p0"] + self.p["R"] * theta

    def sat(self, u):
        us = self.p["u_sat"]
        return min(max(u, -us), us)

    def S(self, dp):
        """Regularised sign(Δp)·√|Δp| and its derivative."""
        q = dp * dp + self.r2
        s = dp / q**0.25
        ds = (0.5 * dp * dp + self.r2) * q**-1.25
        return s, ds

    def bulk(self, P):
        """Cavitation factor g(P) = s(2 − s), s = clamp((P − p_vap)/p_cav, 1e-3, 1), and dg/dP."""
        p = self.p
        s = (P - p["p_vap"]) / p["p_cav"]
        if s >= 1.0:
            return 1.0, 0.0
        if s <= 1e-3:
            s = 1e-3
            return s * (2 - s), 0.0
        return s * (2 - s), (2 - 2 * s) / p["p_cav"]

    def stop(self, x, v):
        """F_stop and its partial derivatives (dF/dx, dF/dv)."""
        p = self.p
        k, d_s, dl = p["k_stop"], p["d_stop"], p["delta_stop"]
        if x < 0.0:
            d = -x
            ramp, dramp = (d / dl, 1 / dl) if d < dl else (1.0, 0.0)
            f = k * d - d_s * ramp * v
            if f > 0.0:
                return f, -k + d_s * dramp * v, -d_s * ramp
            return 0.0, 0.0, 0.0
        if x > self.L:
            d = x - self.L
            ramp, dramp = (d / dl, 1 / dl) if d < dl else (1.0, 0.0)
            f = -k * d - d_s * ramp * v
            if f < 0.0:
                return f, -k - d_s * dramp * v, -d_s * ramp
            return 0.0, 0.0, 0.0
        return 0.0, 0.0, 0.0

    def flows(self, xs, P1, P2):
        """Q1, Q2 and dQ1/dP1, dQ2/dP2, dQ1/dxs, dQ2/dxs."""
        p, kv = self.p, self.kv
        if xs >= 0.0:
            s1, ds1 = self.S(p["Ps"] - P1)
            s2, ds2 = self.S(P2 - p["Pt"])
            return kv * xs * s1, -kv * xs * s2, -kv * xs * ds1, -kv * xs * ds2, kv * s1, -kv * s2
        a = -xs
        s1, ds1 = self.S(P1 - p["Pt"])
        s2, ds2 = self.S(p["Ps"] - P2)
        return -kv * a * s1, kv * a * s2, -kv * a * ds1, -kv * a * ds2, kv * s1, -kv * s2

    def volumes(self, x):
        p = self.p
        V1 = p["V01"] + self.A1 * x
        V2 = p["V02"] + self.A2 * (self.L - x)
        dV1 = self.A1
        dV2 = -self.A2
        if V1 < 0.01 * p["V01"]:
            V1, dV1 = 0.01 * p["V01"], 0.0
        if V2 < 0.01 * p["V02"]:
            V2, dV2 = 0.01 * p["V02"], 0.0
        return V1, V2, dV1, dV2

    def _eval(self, y, u, F_ext, want_jac):
        p = self.p
        x, v, P1, P2, xv = y
        A1, A2, m, be = self.A1, self.A2, self.m_eq, p["beta_e"]
        th = self.theta(x)
        V1, V2, dV1, dV2 = self.volumes(x)
        us = p["u_sat"]
        xs = min(max(xv, -us), us)
        xs_free = -us < xv < us
        Q1, Q2, dQ1dP1, dQ2dP2, dQ1dxs, dQ2dxs = self.flows(xs, P1, P2)
        Ql = p["Ct"] * (P1 - P2)
        g1, dg1 = self.bulk(P1)
        g2, dg2 = self.bulk(P2)
        Fs, dFsdx, dFsdv = self.stop(x, v)
        Fgrav = self.Fg0 * math.cos(th)
        W1 = Q1 - A1 * v - Ql
        W2 = Q2 + A2 * v + Ql
        tau = p["tau_v"]
        f = np.array(
            [
                v,
                (A1 * P1 - A2 * P2 - p["b"] * v - Fgrav - F_ext + Fs) / m,
                be * g1 / V1 * W1,
                be * g2 / V2 * W2,
                (self.sat(u) - xv) / tau if tau > 0 else 0.0,
            ]
        )
        if not want_jac:
            return f
        J = np.zeros((5, 5))
        J[0, 1] = 1.0
        J[1, 0] = (self.Fg0 * math.sin(th) / p["R"] + dFsdx) / m
        J[1, 1] = (-p["b"] + dFsdv) / m
        J[1, 2] = A1 / m
        J[1, 3] = -A2 / m
        c1, c2 = be * g1 / V1, be * g2 / V2
        J[2, 0] = -be * g1 * W1 / V1**2 * dV1
        J[2, 1] = -c1 * A1
        J[2, 2] = be / V1 * (dg1 * W1 + g1 * (dQ1dP1 - p["Ct"]))
        J[2, 3] = c1 * p["Ct"]
        J[3, 0] = -be * g2 * W2 / V2**2 * dV2
        J[3, 1] = c2 * A2
        J[3, 2] = c2 * p["Ct"]
        J[3, 3] = be / V2 * (dg2 * W2 + g2 * (dQ2dP2 - p["Ct"]))
        if xs_free:
            J[2, 4] = c1 * dQ1dxs
            J[3, 4] = c2 * dQ2dxs
        if tau > 0:
            J[4, 4] = -1.0 / tau
        return f, J

    def rhs(self, y, u, F_ext=0.0):
        return self._eval(y, u, F_ext, False)

    def jac(self, y, u, F_ext=0.0):
        return self._eval(y, u, F_ext, True)[1]

    def initial_state(self, theta0, u0, F_ext=0.0):
        """Static equilibrium of the README's "Initialization" section."""
        p = self.p
        P = (self.Fg0 * math.cos(theta0) + F_ext) / (self.A1 - self.A2)
        P = max(P, p["p_vap"] + p["p_cav"])
        return np.array([self.x_of_theta(theta0), 0.0, P, P, self.sat(u0)])


# tight absolute tolerances per state scale: x [m], v [m/s], P [Pa], xv [V]
ATOL = np.array([1e-13, 1e-11, 1e-3, 1e-12, 1e-12])


def reference(plant: Plant, inp, n=N_STEPS, h=H, rtol=RTOL, atol=ATOL, method="Radau"):
    """High-accuracy solution at the communication points, input held over each [t_k, t_k + h)."""
    p = plant.p
    y = plant.initial_state(p["theta_start"], inp(0.0))
    out = np.empty((n + 1, 5))
    out[0] = y
    first = None
    nfev = 0
    for k in range(n):
        t0 = k * h
        u = inp(t0)
        if p["tau_v"] <= 0.0:
            y = y.copy()
            y[4] = plant.sat(u)  # README: spool set to clamp(u) at the start of every step
        kw = dict(jac=lambda t, yy, u=u: plant.jac(yy, u)) if method in ("Radau", "BDF") else {}
        sol = scipy_integrate.solve_ivp(
            lambda t, yy, u=u: plant.rhs(yy, u),
            (t0, t0 + h),
            y,
            method=method,
            rtol=rtol,
            atol=atol,
            first_step=first,
            **kw,
        )
        assert sol.success, f"reference failed at t = {t0}: {sol.message}"
        nfev += sol.nfev
        y = sol.y[:, -1]
        # P >= p_vap after every accepted step (never active in these cases; kept for fidelity)
        y[2] = max(y[2], p["p_vap"])
        y[3] = max(y[3], p["p_vap"])
        if len(sol.t) >= 3:
            first = min(h, max(np.diff(sol.t[-3:])))
        out[k + 1] = y
    return out, nfev


def run_fmu(inp, n=N_STEPS, h=H):
    """theta and x_p at the communication points of an FMU2Slave loop with u held over each step."""
    path = str(fmu_path())
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = fmpy.extract(path)
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="plant",
    )
    try:
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setReal([vr["u"]], [inp(0.0)])
        fmu.exitInitializationMode()
        out_vr = [vr["theta"], vr["x_p"]]
        res = np.empty((n + 1, 2))
        res[0] = fmu.getReal(out_vr)
        t_wall = time.perf_counter()
        for k in range(n):
            t = k * h
            fmu.setReal([vr["u"]], [inp(t)])
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            res[k + 1] = fmu.getReal(out_vr)
        t_wall = time.perf_counter() - t_wall
        n_steps, n_rej = fmu.getInteger([vr["n_steps"], vr["n_rejected"]])
        fmu.terminate()
    finally:
        fmu.freeInstance()
    return res, t_wall, n_steps, n_rej


# --------------------------------------------------------------------------------------------
# cases (u sampled at the communication points t_k = k·h)
# --------------------------------------------------------------------------------------------

def sine_2v_2hz(t):
    return 2.0 * math.sin(2.0 * math.pi * 2.0 * t)


def step_1v(t):
    return 1.0


def ramp_1v_per_s(t):
    return t


CASES = {"sine_2V_2Hz": sine_2v_2hz, "step_1V": step_1v, "ramp_1V_per_s_into_stop": ramp_1v_per_s}


@dataclass
class Result:
    err_free: float
    err_all: float
    err_contact: float
    n_free: int
    t_first_contact: float | None
    wall_ref: float
    wall_fmu: float
    nfev: int
    fmu_steps: int
    fmu_rejected: int
    x_ref: np.ndarray


def first_contact_index(plant: Plant, *xs) -> int | None:
    m = CONTACT_MARGIN
    near = np.zeros_like(xs[0], dtype=bool)
    for x in xs:
        near |= (x <= m) | (x >= plant.L - m)
    idx = np.flatnonzero(near)
    return int(idx[0]) if idx.size else None


def compare(name) -> Result:
    inp = CASES[name]
    plant = Plant()
    t0 = time.perf_counter()
    ref, nfev = reference(plant, inp)
    wall_ref = time.perf_counter() - t0
    fmu_out, wall_fmu, fmu_steps, fmu_rej = run_fmu(inp)
    th_ref = plant.theta(ref[:, 0])
    err = np.abs(fmu_out[:, 0] - th_ref)
    assert np.all(np.isfinite(fmu_out))
    ic = first_contact_index(plant, ref[:, 0], fmu_out[:, 1])
    free = slice(0, ic) if ic is not None else slice(None)
    err_free = float(err[free].max())
    err_contact = float(err[ic:].max()) if ic is not None else 0.0
    r = Result(
        err_free=err_free,
        err_all=float(err.max()),
        err_contact=err_contact,
        n_free=len(err[free]),
        t_first_contact=None if ic is None else ic * H,
        wall_ref=wall_ref,
        wall_fmu=wall_fmu,
        nfev=nfev,
        fmu_steps=fmu_steps,
        fmu_rejected=fmu_rej,
        x_ref=ref[:, 0],
    )
    contact = "none" if ic is None else f"from t = {ic * H:.3f} s"
    print(
        f"\n[{name}] max |dtheta| away from contact {r.err_free:.3e} rad "
        f"({r.n_free} of {N_STEPS + 1} points), in contact {r.err_contact:.3e} rad, overall "
        f"{r.err_all:.3e} rad; contact {contact}\n"
        f"[{name}] wall time: scipy Radau reference {wall_ref:.2f} s ({nfev} rhs evals), "
        f"FMU {wall_fmu * 1e3:.1f} ms for {N_STEPS} doStep ({wall_fmu / N_STEPS * 1e6:.1f} us/step "
        f"incl. fmpy), {fmu_steps} internal steps, {fmu_rej} rejected"
    )
    return r


# --------------------------------------------------------------------------------------------
# tests
# --------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def fmu_available():
    # A missing FMU is a failure, never a skipped check: `cargo xtask test` packs it first.
    if not fmu_path().is_file():
        pytest.fail(f"{fmu_path()} not found: run `cargo xtask fmu` first")
    return fmu_path()


def test_readme_defaults_match_model_description(fmu_available):
    """The defaults re-implemented here (from plant/README.md) are the FMU's start values."""
    md = read_model_description(str(fmu_available))
    start = {v.name: v.start for v in md.modelVariables}
    bad = []
    for k, val in README_DEFAULTS.items():
        fmu_val = float(start[k])
        if not math.isclose(fmu_val, val, rel_tol=1e-12, abs_tol=1e-300):
            bad.append(f"{k}: README {val!r}, FMU {fmu_val!r}")
    assert not bad, "; ".join(bad)
    assert int(start["model"]) == 2
    assert float(start["tau_v"]) == 0.0


def test_analytic_jacobian_matches_finite_differences():
    plant = Plant()
    y = np.array([0.11, 0.05, 3.0e6, 1.2e6, 2.0])
    for u, yy in [(2.0, y), (-1.5, y * [1, -1, 1, 1, -0.75]), (1.0, [0.2 + 5e-5, 0.02, 1e7, 2e5, 1.0])]:
        yy = np.asarray(yy, dtype=float)
        J = plant.jac(yy, u)
        Jfd = np.empty((5, 5))
        for j in range(5):
            e = max(abs(yy[j]), 1.0) * 1e-7
            yp, ym = yy.copy(), yy.copy()
            yp[j] += e
            ym[j] -= e
            Jfd[:, j] = (plant.rhs(yp, u) - plant.rhs(ym, u)) / (2 * e)
        scale = np.abs(Jfd).max(axis=1, keepdims=True) + 1e-30
        assert np.all(np.abs(J - Jfd) / scale < 1e-5), (J, Jfd)


def test_equilibrium_at_rest():
    """u = 0 at the README's initial pressures is an exact rest point of the re-implementation."""
    plant = Plant()
    y0 = plant.initial_state(0.0, 0.0)
    assert abs(y0[2] - 1.405e6) < 1e3  # README: p_start = 1.405 MPa at θ = 0
    f = plant.rhs(y0, 0.0)
    assert np.all(np.abs(f[[0, 2, 3, 4]]) == 0.0)
    assert abs(f[1]) < 1e-9


@pytest.mark.parametrize("name", list(CASES))
def test_theta_matches_radau_reference(fmu_available, name):
    r = compare(name)
    assert r.err_free <= TOL_THETA, f"{name}: max |dtheta| = {r.err_free:.3e} rad away from contact"
    if name.startswith("ramp"):
        # the ramp must really reach the stop, and be mostly free before it
        assert r.t_first_contact is not None and 3.0 < r.t_first_contact < 4.9
        assert r.x_ref[-1] > Plant().L
        assert r.err_contact <= TOL_CONTACT, f"in contact {r.err_contact:.3e} rad"
    else:
        assert r.t_first_contact is None, f"{name} touched an end stop at {r.t_first_contact} s"
        assert r.err_all <= TOL_THETA
