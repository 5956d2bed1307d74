"""The FMI 3.0 Co-Simulation FMUs (target/fmu/fmi3/) in fmpy: they validate against fmpy's
FMI 3.0 schema and checks, every C function of the standard is exported, and they give the
FMI 2.0 FMUs' results bit for bit: in simulate_fmu with parameters, enumerations and inputs,
and in the closed loop of Table 2."""
import ctypes
import os
import re
import shutil

import fmpy
import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from loop_helpers import LAWS, Slave, fmu_path, metrics, script_loop, section4

NAMES = ["tsmcspo", "hydraulic_servo", "valve_amplifier"]


def fmu3_path(name):
    fmu_path(f"{name}.fmu")  # packs both standards
    path = os.path.join(os.path.dirname(fmu_path(f"{name}.fmu")), "fmi3", f"{name}.fmu")
    assert os.path.exists(path), path
    return path


@pytest.mark.parametrize("name", NAMES)
def test_fmi3_fmu_validates(name):
    assert validate_fmu(fmu3_path(name)) == []
    md = read_model_description(fmu3_path(name))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation.modelIdentifier == name
    # The plant declares Model Exchange beside Co-Simulation (test_fmi3_me.py), the sampled
    # controller and the amplifier Co-Simulation only.
    assert (md.modelExchange is not None) == (name == "hydraulic_servo")
    md2 = read_model_description(fmu_path(f"{name}.fmu"))
    # The same table: every FMI 2.0 variable with its value reference, unit and start value,
    # plus the independent variable time that FMI 3.0 requires (the plant: with the der(...) of
    # Model Exchange in both standards).
    # (FMI 3.0's event indicators z_* are variables; FMI 2.0 only counts them.)
    v3 = {v.name: v for v in md.modelVariables if not v.name.startswith("z_")}
    assert set(v3) == {v.name for v in md2.modelVariables} | {"time"}
    assert v3["time"].causality == "independent"
    types = {"Real": "Float64", "Integer": "Int32", "Enumeration": "Enumeration", "Boolean": "Boolean"}
    for v in md2.modelVariables:
        w = v3[v.name]
        assert (w.valueReference, w.causality, w.variability, w.unit, w.displayUnit, w.start) == \
               (v.valueReference, v.causality, v.variability, v.unit, v.displayUnit, v.start), v.name
        assert w.type == types[v.type], v.name
    assert md.instantiationToken != md2.guid


def exported_functions_of_the_standard():
    header = os.path.join(os.path.dirname(fmpy.__file__), "c-code", "fmi3FunctionTypes.h")
    with open(header) as f:
        names = sorted(set(re.findall(r"\b(fmi3\w+)TYPE\b", f.read())))
    assert len(names) > 70, names
    return names


@pytest.mark.parametrize("name", NAMES)
def test_every_fmi3_function_is_exported(name):
    unzip = extract(fmu3_path(name))
    try:
        lib = ctypes.CDLL(os.path.join(unzip, "binaries", "x86_64-linux", f"{name}.so"))
        missing = [f for f in exported_functions_of_the_standard() if not hasattr(lib, f)]
        assert missing == []
        lib.fmi3GetVersion.restype = ctypes.c_char_p
        assert lib.fmi3GetVersion() == b"3.0"
    finally:
        shutil.rmtree(unzip, ignore_errors=True)


def same_bits(r2, r3):
    assert r2.dtype.names == r3.dtype.names
    assert len(r2) == len(r3) > 100
    for k in r2.dtype.names:
        assert np.array_equal(r2[k], r3[k]), k


CASES = [
    ("tsmcspo", {}, None),
    ("tsmcspo", {"controller": 1, "reference": 1, "lambda_d": 12.0}, None),
    ("tsmcspo", {"controller": 3}, ("theta", lambda t: 0.1 * np.sin(3.0 * t))),
    ("hydraulic_servo", {}, None),
    ("hydraulic_servo", {"model": 1}, ("u", lambda t: 2.0 * np.sin(2.0 * t))),
    ("hydraulic_servo", {"beta_e": 8e8}, ("u", lambda t: np.where(t < 0.5, 3.0, -3.0))),
    ("valve_amplifier", {"slew_rate": 40.0, "i_jump": 0.05, "u_threshold": 0.2, "dither_amplitude": 0.02},
     ("u", lambda t: 12.0 * np.sin(3.0 * t))),
]


@pytest.mark.parametrize("name,start_values,signal", CASES)
def test_simulate_fmu_gives_the_fmi2_results_bit_for_bit(name, start_values, signal):
    kwargs = dict(stop_time=2.0, output_interval=0.002, start_values=start_values)
    if signal is not None:
        t = np.arange(0.0, 2.0 + 1e-9, 0.002)
        signal_name, f = signal
        kwargs["input"] = np.array(list(zip(t, f(t))), dtype=[("time", np.float64), (signal_name, np.float64)])
    r2 = simulate_fmu(fmu_path(f"{name}.fmu"), **kwargs)
    r3 = simulate_fmu(fmu3_path(name), **kwargs)
    same_bits(r2, r3)


class Fmi3AsFmi2:
    """An FMU3Slave behind the FMI 2.0 calls `script_loop` makes, so that one loop script
    drives both standards."""

    def __init__(self, fmu, variables):
        self.fmu, self.vars, self.start, self.stop = fmu, variables, 0.0, None

    def setupExperiment(self, startTime=0.0, stopTime=None):
        self.start, self.stop = startTime, stopTime

    def enterInitializationMode(self):
        self.fmu.enterInitializationMode(startTime=self.start, stopTime=self.stop)

    def exitInitializationMode(self):
        self.fmu.exitInitializationMode()

    def getReal(self, vrs):
        return self.fmu.getFloat64(vrs)

    def setReal(self, vrs, values):
        self.fmu.setFloat64(vrs, values)

    def setInteger(self, vrs, values):
        # Enumerations go through fmi3SetInt64, Integers (the selectors among them) through
        # fmi3SetInt32.
        by_vr = {v.valueReference: v for v in self.vars.values()}
        for vr, x in zip(vrs, values):
            if by_vr[vr].type == "Enumeration":
                self.fmu.setInt64([vr], [x])
            else:
                self.fmu.setInt32([vr], [x])

    def doStep(self, currentCommunicationPoint, communicationStepSize):
        _, terminate, _, _ = self.fmu.doStep(currentCommunicationPoint, communicationStepSize)
        assert not terminate

    def terminate(self):
        self.fmu.terminate()

    def freeInstance(self):
        self.fmu.freeInstance()


class Slave3(Slave):
    """`loop_helpers.Slave` over the FMI 3.0 archive of the same FMU."""

    def __init__(self, name, instance_name):
        path = fmu3_path(name[: -len(".fmu")])
        self.md = read_model_description(path)
        self.unzip = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        fmu = FMU3Slave(guid=self.md.instantiationToken, unzipDirectory=self.unzip,
                        modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=instance_name)
        fmu.instantiate()
        self.fmu = Fmi3AsFmi2(fmu, self.vars)


@pytest.mark.parametrize("law", list(LAWS))
def test_closed_loop_in_fmi3_reproduces_the_fmi2_loop_and_table2(law):
    r2 = script_loop(section4(law))
    r3 = script_loop(section4(law), slave=Slave3)
    for k in r2:
        assert np.array_equal(r2[k], r3[k]), k
    # Table 2 as the FMI 2.0 loop test checks it (test_loop.py), here from the FMI 3.0 run.
    m = metrics(r3["t"], r3["e"])
    paper = {"SMC": 0.134, "SMCSPO": 0.0372, "TSMCSPO": 0.0042}
    if law in paper:
        assert paper[law] / 2 <= m["max_error"] <= paper[law] * 2, m
    print(law, m)


@pytest.mark.parametrize("name", NAMES)
def test_fmi3_archive_carries_the_fmi2_binary_under_the_fmi3_platform_tuple(name):
    import zipfile
    with zipfile.ZipFile(fmu3_path(name)) as z3, zipfile.ZipFile(fmu_path(f"{name}.fmu")) as z2:
        # Every FMI 2.0 platform folder has its FMI 3.0 tuple, with the very same binary.
        tuples = {"linux64": "x86_64-linux", "win64": "x86_64-windows"}
        fmi2_binaries = [n for n in z2.namelist() if n.startswith("binaries/")]
        assert f"binaries/linux64/{name}.so" in fmi2_binaries, fmi2_binaries
        expected = ["modelDescription.xml", "documentation/index.html"]
        for n in fmi2_binaries:
            _, folder, file = n.split("/")
            expected.append(f"binaries/{tuples[folder]}/{file}")
            assert z3.read(expected[-1]) == z2.read(n), n
        if f"binaries/win64/{name}.dll" in fmi2_binaries:
            # A full pack: FMI 3.0 alone also carries aarch64-linux (FMI 2.0 names no folder
            # for it), an AArch64 ELF (e_machine 183).
            arm = z3.read(f"binaries/aarch64-linux/{name}.so")
            assert arm[:4] == b"\x7fELF" and int.from_bytes(arm[18:20], "little") == 183
            expected.append(f"binaries/aarch64-linux/{name}.so")
        names = sorted(z3.namelist())
        assert names == sorted(expected), names
        html = z3.read("documentation/index.html").decode()
        assert "FMI 3.0 Co-Simulation FMU" in html
        md = read_model_description(fmu3_path(name))
        assert md.instantiationToken in html
        for v in md.modelVariables:
            assert f"<code>{v.name}</code>" in html, v.name
