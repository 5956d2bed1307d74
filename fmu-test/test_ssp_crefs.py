"""Every shipped SSP (target/fmu/*.ssp) applies every binding in OMSimulator's resolution of
names, and every connection joins declared variables of the components' FMUs.

OMSimulator (OpenModelica, v3.0.0) does not install here (no package registry has it), so its
rule is stated here as a function of what its Python front end (`OMSimulatorPython3 FILE.ssp`)
does with a binding `NAME` on a component `C` of the system `S`: it knows the system, each
component and each declared connector under its SSD name (`S`, `S.C`, `S.C.k`) and maps them to
its own paths (`model.root`, `model.root.C`, `model.root.C.k`). It drops the leading segments
of `NAME` that equal the trailing segments of `S.C`; a known name is then taken as it maps.
Otherwise the longest known prefix of `S.C.NAME` is mapped and every further segment that
appears anywhere in the mapped path (`model`, `root`, `C`) is dropped. Anything else than
`model.root.C.NAME` sets another variable, or the component itself, and is lost without a word:
a selector `controller` on a component `controller`, and the plant's `model` (OMSimulator's own
top level) unless it is a declared connector."""
import glob
import io
import os
import zipfile
from xml.etree import ElementTree

from loop_helpers import fmu_path, target_dir

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
SHIPPED = {"hydraulic_servo_tsmcspo.ssp", "hydraulic_servo_split.ssp", "hydraulic_servo_split_tsmcspo.ssp"}
TOP = ["model", "root"]


def omsimulator_path(known, system, component, name):
    """The path OMSimulator sets for the binding `name` of `component` in `system`, or None
    where it finds no known prefix; `known` maps SSD names to its paths (see the module)."""
    here = [system, component]
    parts = name.split(".")
    overlap = max([i for i in range(1, min(len(here), len(parts)) + 1) if here[-i:] == parts[:i]], default=0)
    direct = ".".join(here + parts[overlap:])
    if direct in known:
        return known[direct]
    full = here + parts
    for i in range(len(full), 0, -1):
        prefix = ".".join(full[:i])
        if prefix in known:
            mapped = known[prefix].split(".")
            return ".".join(mapped + [p for p in full[i:] if p not in mapped])
    return None


def known_names(system, connectors, components):
    """What OMSimulator knows of a flat system: `connectors` its own, `components` as
    {name: [connector names]}."""
    known = {system: ".".join(TOP)}
    known.update({f"{system}.{k}": ".".join(TOP + [k]) for k in connectors})
    for c, own in components.items():
        known[f"{system}.{c}"] = ".".join(TOP + [c])
        known.update({f"{system}.{c}.{k}": ".".join(TOP + [c, k]) for k in own})
    return known


def test_the_rule_loses_the_bindings_omsimulator_reported():
    """The two it dropped in the loop as it was shipped (components `controller`, `plant`, no
    parameter connectors): "Unknown signal model.root.controller." and "... model.root.plant."."""
    known = known_names("loop", [], {"controller": ["theta", "u"], "plant": ["u", "theta"]})
    assert omsimulator_path(known, "loop", "controller", "controller") == "model.root.controller"
    assert omsimulator_path(known, "loop", "plant", "model") == "model.root.plant"
    assert omsimulator_path(known, "loop", "controller", "reference") == "model.root.controller.reference"
    # A declared connector is found as it is; a component named after no variable keeps it.
    known = known_names("loop", [], {"tsmcspo": ["controller"], "servo": ["model"]})
    assert omsimulator_path(known, "loop", "tsmcspo", "controller") == "model.root.tsmcspo.controller"
    assert omsimulator_path(known, "loop", "servo", "model") == "model.root.servo.model"


def fmu_variables(archive, source):
    """{name: (causality, type)} of the FMU at `source` inside the SSP `archive`."""
    with zipfile.ZipFile(io.BytesIO(archive.read(source))) as fmu:
        md = ElementTree.fromstring(fmu.read("modelDescription.xml"))
    out = {}
    for v in md.iter("ScalarVariable"):
        kind = next(t.tag for t in v if t.tag in ("Real", "Integer", "Boolean", "String", "Enumeration"))
        out[v.get("name")] = (v.get("causality", "local"), kind)
    return out


def connectors_of(node):
    """{name: (kind, type)} of the `ssd:Connectors` of an element or system."""
    out = {}
    for c in node.findall("ssd:Connectors/ssd:Connector", NS):
        types = [t.tag.split("}")[1] for t in c if t.tag.startswith("{%s}" % NS["ssc"])]
        out[c.get("name")] = (c.get("kind"), types[0] if types else None)
    return out


def shipped():
    fmu_path("tsmcspo.fmu")
    found = sorted(glob.glob(os.path.join(target_dir(), "fmu", "*.ssp")))
    assert SHIPPED <= {os.path.basename(p) for p in found}, found
    return found


def problems(path):
    """Every binding OMSimulator would not apply to the variable it names, and every connector
    or connection end that is not a variable of its component's FMU, of the SSP at `path`."""
    bad = []
    with zipfile.ZipFile(path) as archive:
        system = ElementTree.fromstring(archive.read("SystemStructure.ssd")).find("ssd:System", NS)
        name = system.get("name")
        elements = list(system.find("ssd:Elements", NS))
        nested = [e.get("name") for e in elements if e.tag != "{%s}Component" % NS["ssd"]]
        assert not nested, f"{path}: the rule is written for flat systems; nested: {nested}"
        own = connectors_of(system)
        components = {c.get("name"): (c, connectors_of(c), fmu_variables(archive, c.get("source")))
                      for c in elements}
        known = known_names(name, own, {c: list(k) for c, (_, k, _) in components.items()})
        for c, (node, declared, variables) in components.items():
            for k, (kind, value_type) in declared.items():
                if variables.get(k) != (kind, value_type):
                    bad.append(f"connector {c}.{k} ({kind}, {value_type}): the FMU has {variables.get(k)}")
            for binding in node.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS):
                assert binding.get("source") is None, f"{path}: {c} binds an external set"
                for p in binding.findall(".//ssv:Parameter", NS):
                    value_type = p[0].tag.split("}")[1]
                    target = omsimulator_path(known, name, c, p.get("name"))
                    if target != ".".join(TOP + [c, p.get("name")]):
                        bad.append(f"binding {p.get('name')} on {c}: OMSimulator sets {target}")
                    elif variables.get(p.get("name")) != ("parameter", value_type):
                        bad.append(f"binding {p.get('name')} on {c} ({value_type}): the FMU has "
                                   f"{variables.get(p.get('name'))}")
        if system.find("ssd:ParameterBindings", NS) is not None:
            bad.append("a system-level binding: libcosim and Ecos ignore those")
        for n in system.findall("ssd:Connections/ssd:Connection", NS):
            for side in ("start", "end"):
                element, connector = n.get(f"{side}Element"), n.get(f"{side}Connector")
                end = f"{name}.{element}.{connector}" if element else f"{name}.{connector}"
                if end not in known:
                    bad.append(f"connection {side} {element}.{connector}: not a declared connector")
    return bad


def test_every_binding_and_connection_of_every_shipped_ssp_resolves_in_omsimulator():
    found = {os.path.basename(p): problems(p) for p in shipped()}
    assert found == {name: [] for name in found}
