"""The electrical half of a DC motor as an e-drive tool would export it (built with pythonfmu):
armature voltage [V] and shaft speed [rad/s] in, current [A] and air-gap torque [N·m] out.

    L·di/dt = u - R·i - k_m·ω,   τ = k_m·i

exact per step for held u and ω (first order). Every output is a state (no direct
feedthrough). Coupled with MotorMechanical.py (J·ω̇ = τ - b·ω - τ_load) and for L -> 0 the motor
is eq. 32 in volts and radians:
    J1 = J·R/k_m,   D1 = b·R/k_m + k_m
at the defaults (R = 2 Ω, k_m = 0.5 V·s/rad, J = 0.05 kg·m², b = 0.01 N·m·s/rad):
    J1 = 0.2 V·s²/rad,  D1 = 0.54 V·s/rad  (J1/D1 = 0.37 s; L/R = 1 ms lengthens it by 0.3 %).
"""
import math

from declared import DeclaredSlave, Quantity
from pythonfmu import Fmi2Causality, Fmi2Variability


class MotorElectrical(DeclaredSlave):
    author = "fmu-test"
    description = "DC motor, electrical part: V and rad/s in, A and N.m out"
    dependencies = {"current": [], "torque": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.voltage = 0.0
        self.speed = 0.0
        self.R = 2.0
        self.L = 2e-3
        self.k_m = 0.5
        self.current = 0.0
        self.register_variable(Quantity("voltage", "V", -24.0, 24.0, causality=Fmi2Causality.input,
                                        description="armature voltage"))
        self.register_variable(Quantity("speed", "rad/s", causality=Fmi2Causality.input,
                                        description="shaft speed (back EMF)"))
        self.register_variable(Quantity("current", "A", causality=Fmi2Causality.output))
        self.register_variable(Quantity("torque", "N.m", causality=Fmi2Causality.output))
        for name, unit, what in (("R", "Ohm", "armature resistance"), ("L", "H", "armature inductance"),
                                 ("k_m", "V.s/rad", "motor constant (torque per ampere)")):
            self.register_variable(Quantity(name, unit, causality=Fmi2Causality.parameter, description=what,
                                            variability=Fmi2Variability.tunable))

    @property
    def torque(self):
        return self.k_m * self.current

    def exit_initialization_mode(self):
        for name in ("R", "L", "k_m"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} = {getattr(self, name)} must be > 0")
        self.current = 0.0

    def do_step(self, current_time, step_size):
        i_inf = (self.voltage - self.k_m * self.speed) / self.R
        self.current = i_inf + (self.current - i_inf) * math.exp(-step_size * self.R / self.L)
        return True
