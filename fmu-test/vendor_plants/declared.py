"""What pythonfmu 0.7 leaves out of a modelDescription.xml and a vendor's FMU declares: units
(with their UnitDefinitions), ranges, and the outputs' dependencies in ModelStructure.

    class Valve(DeclaredSlave):
        dependencies = {"q_a": ["p_s", "p_t", "p_a"], "spool": []}
        ...
        self.register_variable(Quantity("p_a", "bar", causality=Fmi2Causality.input))

An output missing from `dependencies` is written without the attribute (it may depend on every
input, FMI 2.0 section 3.3.1); an empty list means it depends on no input (a state). Every output
is also an InitialUnknown (calculated at initialization from all inputs and parameters).
"""
from xml.etree.ElementTree import Element

from pythonfmu import Fmi2Slave, Real

# SI base-unit exponents and factor of every unit a fixture declares (value_SI = factor·value).
UNITS = {
    "bar": dict(kg=1, m=-1, s=-2, factor=1e5),
    "Pa": dict(kg=1, m=-1, s=-2),
    "mA": dict(A=1, factor=1e-3),
    "A": dict(A=1),
    "V": dict(kg=1, m=2, s=-3, A=-1),
    "Ohm": dict(kg=1, m=2, s=-3, A=-2),
    "H": dict(kg=1, m=2, s=-2, A=-2),
    "V.s/rad": dict(kg=1, m=2, s=-2, A=-1, rad=-1),
    "l/min": dict(m=3, s=-1, factor=1e-3 / 60.0),
    "l/(min.bar)": dict(kg=-1, m=4, s=1, factor=1e-3 / 60.0 / 1e5),
    "m3/s": dict(m=3, s=-1),
    "m": dict(m=1),
    "m/s": dict(m=1, s=-1),
    "m2": dict(m=2),
    "m3": dict(m=3),
    "kg": dict(kg=1),
    "kg.m2": dict(kg=1, m=2),
    "N": dict(kg=1, m=1, s=-2),
    "N/m": dict(kg=1, s=-2),
    "N.s/m": dict(kg=1, s=-1),
    "N.m": dict(kg=1, m=2, s=-2),
    "N.m.s/rad": dict(kg=1, m=2, s=-1, rad=-1),
    "rad": dict(rad=1),
    "rad/s": dict(rad=1, s=-1),
    "s": dict(s=1),
    "Hz": dict(s=-1),
    "1": dict(),
}


class Quantity(Real):
    """A Real with a unit (one of UNITS) and optionally a declared [min, max]."""

    def __init__(self, name, unit, lo=None, hi=None, **kwargs):
        super().__init__(name, **kwargs)
        if unit not in UNITS:
            raise ValueError(f"{name}: unit {unit} has no definition in declared.UNITS")
        self.unit = unit
        self.bounds = (lo, hi)

    def to_xml(self):
        node = super().to_xml()
        real = node.find("Real")
        real.set("unit", self.unit)
        for key, value in zip(("min", "max"), self.bounds):
            if value is not None:
                real.set(key, f"{value:.16g}")
        return node


class DeclaredSlave(Fmi2Slave):
    """An Fmi2Slave whose modelDescription.xml carries UnitDefinitions for its Quantity variables
    and the dependencies of its outputs (class attribute `dependencies`: output -> inputs)."""

    dependencies = {}

    def to_xml(self, model_options=dict()):
        root = super().to_xml(model_options)
        used = sorted({v.unit for v in self.vars.values() if isinstance(v, Quantity)})
        if used:
            units = Element("UnitDefinitions")
            for name in used:
                unit = Element("Unit", {"name": name})
                base = {k: str(e) for k, e in UNITS[name].items() if k != "factor"}
                if "factor" in UNITS[name]:
                    base["factor"] = f"{UNITS[name]['factor']:.16g}"
                unit.append(Element("BaseUnit", base))
                units.append(unit)
            # FMI 2.0 order: CoSimulation, UnitDefinitions, TypeDefinitions, LogCategories, ...
            position = [child.tag for child in root].index("CoSimulation") + 1
            root.insert(position, units)
        index = {v.name: i + 1 for i, v in enumerate(self.vars.values())}
        outputs = root.find("ModelStructure/Outputs")
        for unknown in [] if outputs is None else outputs:
            name = list(self.vars.values())[int(unknown.get("index")) - 1].name
            if name in self.dependencies:
                deps = self.dependencies[name]
                unknown.set("dependencies", " ".join(str(index[d]) for d in deps))
                if deps:
                    unknown.set("dependenciesKind", " ".join("dependent" for _ in deps))
        if outputs is not None:
            # Every output is calculated in initialization mode (from all inputs and parameters).
            initial = Element("InitialUnknowns")
            for unknown in outputs:
                initial.append(Element("Unknown", {"index": unknown.get("index")}))
            root.find("ModelStructure").append(initial)
        return root
