"""A two-coil proportional valve as its maker would export it (built with pythonfmu, not by this
project): solenoid currents in mA, pressures in bar, flows in l/min. The equations are in
hydraulics.py: spool y = (i_a - i_b)/i_nom with the lag tau_spool (exact for a held current),
critically lapped orifices with the regularised square-root law.

The flows are direct feedthrough of the pressures (ModelStructure says so); the currents act
through the spool lag only, so q_a, q_b do not depend on i_a, i_b within a step (tau_spool > 0).
Rated: q_nom = 24 l/min per edge at dp_nom = 50 bar and full spool; so at p_s = 100 bar,
p_t = 0 and the chambers at 50 bar the flow gain is Kq = 24 l/min per unit spool (4e-4 m3/s).
The FMU's default tau_spool is 1 ms; valve_cylinder/SystemStructure.ssd binds 0.5 ms inline.
"""
import math

from declared import DeclaredSlave, Quantity
from hydraulics import BAR, LITRE_PER_MINUTE, spool_after, spool_target, valve_flows
from pythonfmu import Fmi2Causality, Fmi2Variability


class TwoCoilValve(DeclaredSlave):
    author = "fmu-test"
    description = "two-coil proportional valve: currents in mA, pressures in bar, flows in l/min"
    dependencies = {"q_a": ["p_s", "p_t", "p_a"], "q_b": ["p_s", "p_t", "p_b"], "spool": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.i_a = 0.0
        self.i_b = 0.0
        self.p_s = 100.0
        self.p_t = 0.0
        self.p_a = 50.0
        self.p_b = 50.0
        self.i_nom = 800.0
        self.tau_spool = 1e-3  # the system binds 0.5 ms inline
        self.q_nom = 24.0
        self.dp_nom = 50.0
        self.dp_reg = 0.5
        self.spool = 0.0
        inp, par = Fmi2Causality.input, Fmi2Causality.parameter
        self.register_variable(Quantity("i_a", "mA", 0.0, 1000.0, causality=inp,
                                        description="coil A current (opens P->A, B->T)"))
        self.register_variable(Quantity("i_b", "mA", 0.0, 1000.0, causality=inp,
                                        description="coil B current (opens P->B, A->T)"))
        for name, what in (("p_s", "supply"), ("p_t", "tank"), ("p_a", "port A"), ("p_b", "port B")):
            self.register_variable(Quantity(name, "bar", causality=inp, description=f"{what} pressure"))
        self.register_variable(Quantity("q_a", "l/min", causality=Fmi2Causality.output,
                                        description="flow out of port A into the load"))
        self.register_variable(Quantity("q_b", "l/min", causality=Fmi2Causality.output,
                                        description="flow out of port B into the load"))
        self.register_variable(Quantity("spool", "1", causality=Fmi2Causality.output,
                                        description="spool position, -1..1"))
        for name, unit, what in (("i_nom", "mA", "coil current for the full spool stroke"),
                                 ("tau_spool", "s", "spool time constant (0: instant)"),
                                 ("q_nom", "l/min", "rated flow per edge at full spool and dp_nom"),
                                 ("dp_nom", "bar", "rated pressure drop per edge"),
                                 ("dp_reg", "bar", "laminar region of the orifice law")):
            self.register_variable(Quantity(name, unit, causality=par, description=what,
                                            variability=Fmi2Variability.tunable))

    def _target(self):
        return spool_target(self.i_a, self.i_b, self.i_nom)

    def _flows(self):
        y = self.spool if self.tau_spool > 0.0 else self._target()
        kv = self.q_nom * LITRE_PER_MINUTE / math.sqrt(self.dp_nom * BAR)
        q_a, q_b = valve_flows(y, self.p_s * BAR, self.p_t * BAR, self.p_a * BAR, self.p_b * BAR,
                               kv, self.dp_reg * BAR)
        return q_a / LITRE_PER_MINUTE, q_b / LITRE_PER_MINUTE

    @property
    def q_a(self):
        return self._flows()[0]

    @property
    def q_b(self):
        return self._flows()[1]

    def exit_initialization_mode(self):
        for name in ("i_nom", "q_nom", "dp_nom"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} = {getattr(self, name)} must be > 0")
        for name in ("tau_spool", "dp_reg"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"{name} = {getattr(self, name)} must be >= 0")
        self.spool = self._target()

    def do_step(self, current_time, step_size):
        self.spool = spool_after(self.spool, self._target(), self.tau_spool, step_size)
        return True
