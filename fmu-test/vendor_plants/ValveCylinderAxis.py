"""TwoCoilValve and LoadCylinder as one FMU (built with pythonfmu, not by this project): the
same equations (hydraulics.py), integrated together, so the axis without co-simulation coupling.
Coil currents in mA in, rod position [m], velocity [m/s] and chamber pressures [bar] out.

Analytic linearisation (hydraulics.linearization) at the defaults, for a command u [V] driving
the coils through k_i = 80 mA/V (i_a for u > 0, i_b for u < 0) and θ = k_theta·x with
k_theta = 2 rad/m:
    Kq = 24 l/min = 4e-4 m3/s,  A = 1e-3 m2,  C_l = 3.75 l/(min·bar) = 6.25e-10 m3/(s·Pa),
    m = 100 kg,  c = 400 N·s/m,  i_nom = 800 mA
    J1 = 800·6.25e-10·100 / (80·2·4e-4·1e-3)          = 0.78125 V·s²/rad
    D1 = 800·(6.25e-10·400 + 1e-6) / (80·2·4e-4·1e-3) = 15.625  V·s/rad
so J1/D1 = 50 ms; the spool lag (0.5 ms) and the pressures' pole (C_h/C_l ≈ 0.1 to 0.2 ms over
the stroke) lengthen that lag by about 1.3 %. The steady rod velocity per coil current is
Kq·A/(C_l·c + A²)/i_nom = 0.4 mm/s per mA.
"""
import math

from declared import DeclaredSlave, Quantity
from hydraulics import BAR, LITRE_PER_MINUTE, rk4, spool_target, valve_flows
from LoadCylinder import PARAMETERS as CYLINDER, cylinder_of
from pythonfmu import Fmi2Causality, Fmi2Variability

VALVE = (
    ("i_nom", "mA", 800.0, "coil current for the full spool stroke"),
    ("tau_spool", "s", 5e-4, "spool time constant (0: instant)"),
    ("q_nom", "l/min", 24.0, "rated flow per edge at full spool and dp_nom"),
    ("dp_nom", "bar", 50.0, "rated pressure drop per edge"),
    ("dp_reg", "bar", 0.5, "laminar region of the orifice law"),
)


class ValveCylinderAxis(DeclaredSlave):
    author = "fmu-test"
    description = "two-coil valve and cylinder with load in one FMU: mA in, m and m/s out"
    dependencies = {"x": [], "v": [], "p_a": [], "p_b": [], "spool": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.i_a = self.i_b = 0.0
        self.p_s, self.p_t, self.F_load = 100.0, 0.0, 0.0
        for name, _, default, _ in VALVE + CYLINDER:
            setattr(self, name, default)
        self.x, self.v, self.p_a, self.p_b, self.spool = self.x_start, 0.0, self.p_start, self.p_start, 0.0
        inp = Fmi2Causality.input
        self.register_variable(Quantity("i_a", "mA", 0.0, 1000.0, causality=inp, description="coil A current"))
        self.register_variable(Quantity("i_b", "mA", 0.0, 1000.0, causality=inp, description="coil B current"))
        self.register_variable(Quantity("p_s", "bar", causality=inp, description="supply pressure"))
        self.register_variable(Quantity("p_t", "bar", causality=inp, description="tank pressure"))
        self.register_variable(Quantity("F_load", "N", causality=inp, description="load force against x"))
        for name, unit, what in (("x", "m", "rod position"), ("v", "m/s", "rod velocity"),
                                 ("p_a", "bar", "chamber A pressure"), ("p_b", "bar", "chamber B pressure"),
                                 ("spool", "1", "spool position, -1..1")):
            self.register_variable(Quantity(name, unit, causality=Fmi2Causality.output, description=what))
        for name, unit, _, what in VALVE + CYLINDER:
            self.register_variable(Quantity(name, unit, causality=Fmi2Causality.parameter, description=what,
                                            variability=Fmi2Variability.tunable))
        self._cyl = None

    def exit_initialization_mode(self):
        self._cyl = cylinder_of(self)
        for name in ("i_nom", "q_nom", "dp_nom"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} = {getattr(self, name)} must be > 0")
        self.x, self.v = self.x_start, 0.0
        self.p_a = self.p_b = self.p_start
        self.spool = spool_target(self.i_a, self.i_b, self.i_nom)

    def do_step(self, current_time, step_size):
        cyl, f = self._cyl, self.F_load
        target = spool_target(self.i_a, self.i_b, self.i_nom)
        kv = self.q_nom * LITRE_PER_MINUTE / math.sqrt(self.dp_nom * BAR)
        p_s, p_t, dp_reg, tau = self.p_s * BAR, self.p_t * BAR, self.dp_reg * BAR, self.tau_spool

        def rhs(s):
            y = s[4] if tau > 0.0 else target
            q_a, q_b = valve_flows(y, p_s, p_t, s[2], s[3], kv, dp_reg)
            return cyl.rhs(s[:4], q_a, q_b, f) + (((target - s[4]) / tau) if tau > 0.0 else 0.0,)

        s = rk4(rhs, (self.x, self.v, self.p_a * BAR, self.p_b * BAR, self.spool), step_size, self.h_internal)
        self.x, self.v, self.p_a, self.p_b = s[0], s[1], s[2] / BAR, s[3] / BAR
        self.spool = s[4] if tau > 0.0 else target
        return True
