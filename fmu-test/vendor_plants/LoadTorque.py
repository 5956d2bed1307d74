"""A test bench's load as a system tool ships it with a drive (built with pythonfmu): a constant
load torque [N·m] from t = 0, the parameter `torque` (loaded_motor/SystemStructure.ssd binds
3 N·m). No inputs; the output is a constant."""
from declared import DeclaredSlave, Quantity
from pythonfmu import Fmi2Causality, Fmi2Variability


class LoadTorque(DeclaredSlave):
    author = "fmu-test"
    description = "constant load torque [N.m] from t = 0"
    dependencies = {"tau": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.torque = 1.0
        self.tau = 0.0
        self.register_variable(Quantity("tau", "N.m", causality=Fmi2Causality.output,
                                        description="load torque"))
        self.register_variable(Quantity("torque", "N.m", causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable,
                                        description="the constant load torque"))

    def exit_initialization_mode(self):
        self.tau = self.torque

    def do_step(self, current_time, step_size):
        self.tau = self.torque
        return True
