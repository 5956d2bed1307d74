"""A test-bench stimulus as a system tool ships it with a valve (built with pythonfmu): a sine
command split onto the two coils, i_a = max(s, 0), i_b = max(-s, 0) with
s = amplitude·sin(2π·frequency·t) [mA]. Its outputs are the values at the step's end."""
import math

from declared import DeclaredSlave, Quantity
from pythonfmu import Fmi2Causality, Fmi2Variability


class CoilStimulus(DeclaredSlave):
    author = "fmu-test"
    description = "sine stimulus onto two coils [mA]"
    dependencies = {"i_a": [], "i_b": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.amplitude = 200.0
        self.frequency = 0.5
        self.i_a = self.i_b = 0.0
        self.register_variable(Quantity("i_a", "mA", causality=Fmi2Causality.output, description="coil A"))
        self.register_variable(Quantity("i_b", "mA", causality=Fmi2Causality.output, description="coil B"))
        self.register_variable(Quantity("amplitude", "mA", causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable))
        self.register_variable(Quantity("frequency", "Hz", causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable))

    def _set(self, t):
        s = self.amplitude * math.sin(2.0 * math.pi * self.frequency * t)
        self.i_a, self.i_b = max(s, 0.0), max(-s, 0.0)

    def setup_experiment(self, start_time, stop_time, tolerance):
        self._start = start_time

    def exit_initialization_mode(self):
        self._set(getattr(self, "_start", 0.0))

    def do_step(self, current_time, step_size):
        self._set(current_time + step_size)
        return True
