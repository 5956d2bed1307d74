"""The mechanical half of a DC motor with its load (built with pythonfmu): torque [N·m] in,
shaft angle [rad] and speed [rad/s] out.

    J·ω̇ = τ - b·ω - τ_load,   φ̇ = ω

exact per step for held torques. With MotorElectrical.py it forms the motor whose eq. 32
equivalent that file's docstring gives."""
import math

from declared import DeclaredSlave, Quantity
from pythonfmu import Fmi2Causality, Fmi2Variability


class MotorMechanical(DeclaredSlave):
    author = "fmu-test"
    description = "DC motor, mechanical part: N.m in, rad and rad/s out"
    dependencies = {"angle": [], "speed": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.torque = 0.0
        self.load_torque = 0.0
        self.J = 0.05
        self.b = 0.01
        self.angle_start = 0.0
        self.angle = 0.0
        self.speed = 0.0
        self.register_variable(Quantity("torque", "N.m", causality=Fmi2Causality.input, description="motor torque"))
        self.register_variable(Quantity("load_torque", "N.m", causality=Fmi2Causality.input,
                                        description="load torque against the motion"))
        self.register_variable(Quantity("angle", "rad", causality=Fmi2Causality.output))
        self.register_variable(Quantity("speed", "rad/s", causality=Fmi2Causality.output))
        for name, unit, what in (("J", "kg.m2", "inertia of rotor and load"),
                                 ("b", "N.m.s/rad", "viscous friction"),
                                 ("angle_start", "rad", "initial angle")):
            self.register_variable(Quantity(name, unit, causality=Fmi2Causality.parameter, description=what,
                                            variability=Fmi2Variability.tunable))

    def exit_initialization_mode(self):
        if not self.J > 0.0 or not self.b >= 0.0:
            raise ValueError(f"J = {self.J} must be > 0 and b = {self.b} >= 0")
        self.angle, self.speed = self.angle_start, 0.0

    def do_step(self, current_time, step_size):
        tau = self.torque - self.load_torque
        if self.b > 0.0:
            w_inf, t_m = tau / self.b, self.J / self.b
            decay = math.exp(-step_size / t_m)
            self.angle += w_inf * step_size + (self.speed - w_inf) * t_m * (1.0 - decay)
            self.speed = w_inf + (self.speed - w_inf) * decay
        else:
            a = tau / self.J
            self.angle += self.speed * step_size + 0.5 * a * step_size * step_size
            self.speed += a * step_size
        return True
