"""A double-rod cylinder with a moving load as a hydraulic tool would export it (built with
pythonfmu, not by this project): flows in l/min in, chamber pressures in bar out, rod position
[m] and velocity [m/s] out. The equations are in hydraulics.py (`Cylinder`).

With the valve of TwoCoilValve.py (Kq = 24 l/min per unit spool at the defaults) the axis
linearises, for the bleed C_l dominating the valve's own pressure gain and the pressures fast
(beta -> inf, tau_spool -> 0), to eq. 32 in the controller's units; see `hydraulics.linearization`
(ValveCylinderAxis.py's docstring gives the numbers, for mass = 100 kg and damping = 400 N·s/m,
which valve_cylinder/cylinder.ssv binds; this FMU's own defaults are a generic 60 kg and
300 N·s/m). Every output is a state: no direct feedthrough.
"""
from declared import DeclaredSlave, Quantity
from hydraulics import BAR, LITRE_PER_MINUTE, Cylinder, rk4
from pythonfmu import Fmi2Causality, Fmi2Variability

# name, unit, default, description (the SI value is what the unit says times hydraulics' factors)
PARAMETERS = (
    ("area", "m2", 1e-3, "piston area, both sides (double rod)"),
    ("stroke", "m", 0.5, "stroke L"),
    ("V0", "m3", 5e-5, "dead volume of each chamber (hoses included)"),
    ("beta", "bar", 12000.0, "bulk modulus of the oil"),
    ("c_leak", "l/(min.bar)", 3.75, "laminar cross-port bleed A<->B"),
    ("mass", "kg", 100.0, "piston, rod and load"),
    ("damping", "N.s/m", 400.0, "viscous friction of piston and load"),
    ("k_stop", "N/m", 1e7, "end-stop stiffness"),
    ("d_stop", "N.s/m", 1e4, "end-stop damping"),
    ("x_start", "m", 0.05, "initial rod position"),
    ("p_start", "bar", 50.0, "initial pressure of both chambers"),
    ("h_internal", "s", 5e-5, "largest internal RK4 step"),
)


def cylinder_of(obj):
    """The SI `Cylinder` of an object with PARAMETERS' attributes, checked."""
    for name, _, _, _ in PARAMETERS:
        value = getattr(obj, name)
        ok = value >= 0.0 if name in ("c_leak", "damping", "d_stop", "x_start", "p_start") else value > 0.0
        if not (ok and value < float("inf")):
            raise ValueError(f"{name} = {value} out of range")
    if obj.x_start > obj.stroke:
        raise ValueError(f"x_start = {obj.x_start} beyond the stroke {obj.stroke}")
    return Cylinder(obj.area, obj.stroke, obj.V0, obj.beta * BAR, obj.c_leak * LITRE_PER_MINUTE / BAR,
                    obj.mass, obj.damping, obj.k_stop, obj.d_stop)


class LoadCylinder(DeclaredSlave):
    author = "fmu-test"
    description = "double-rod cylinder with load: flows in l/min, pressures in bar, position in m"
    dependencies = {"p_a": [], "p_b": [], "x": [], "v": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.q_a = 0.0
        self.q_b = 0.0
        self.F_load = 0.0
        for name, _, default, _ in PARAMETERS:
            setattr(self, name, default)
        # The tool's generic load; valve_cylinder/cylinder.ssv binds the axis' 100 kg, 400 N.s/m.
        self.mass, self.damping = 60.0, 300.0
        self.p_a = self.p_b = self.p_start
        self.x = self.x_start
        self.v = 0.0
        inp = Fmi2Causality.input
        self.register_variable(Quantity("q_a", "l/min", causality=inp, description="flow into chamber A"))
        self.register_variable(Quantity("q_b", "l/min", causality=inp, description="flow into chamber B"))
        self.register_variable(Quantity("F_load", "N", causality=inp, description="load force against x"))
        for name, unit, what in (("p_a", "bar", "chamber A pressure"), ("p_b", "bar", "chamber B pressure"),
                                 ("x", "m", "rod position"), ("v", "m/s", "rod velocity")):
            self.register_variable(Quantity(name, unit, causality=Fmi2Causality.output, description=what))
        for name, unit, _, what in PARAMETERS:
            self.register_variable(Quantity(name, unit, causality=Fmi2Causality.parameter, description=what,
                                            variability=Fmi2Variability.tunable))
        self._cyl = None

    def exit_initialization_mode(self):
        self._cyl = cylinder_of(self)
        self.x, self.v = self.x_start, 0.0
        self.p_a = self.p_b = self.p_start

    def do_step(self, current_time, step_size):
        q_a, q_b, f = self.q_a * LITRE_PER_MINUTE, self.q_b * LITRE_PER_MINUTE, self.F_load
        cyl = self._cyl
        s = rk4(lambda s: cyl.rhs(s, q_a, q_b, f), (self.x, self.v, self.p_a * BAR, self.p_b * BAR),
                step_size, self.h_internal)
        self.x, self.v, self.p_a, self.p_b = s[0], s[1], s[2] / BAR, s[3] / BAR
        return True
