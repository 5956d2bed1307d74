"""Benchmark of the 40 s closed loop (20000 steps of 2 ms), printed side by side:

1. the native master (`closed-loop bench`: the loop through the FMI C API, best of 5);
2. fmpy driving the same loop over the two real FMUs (FMU2Slave, the calls of
   fmu-test/loop_helpers.script_loop);
3. fmpy's own floor: the same loop shape (same getReal/setReal/doStep calls with the same
   numbers of values) over two trivial FMUs whose functions do nothing. fmpy ships no FMUs,
   so this script writes them: one C file against fmpy's bundled FMI 2.0 headers
   (fmpy/c-code), compiled with the system C compiler (cc) into two FMUs.

Targets: native >= 800x real time; fmpy over the real FMUs <= 1.2x its floor.
Run: .venv/bin/python benches/loop.py   (after `cargo xtask fmu`)
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import uuid
import zipfile

import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "fmu-test"))
from loop_helpers import fmu_path, native, section4  # noqa: E402

T_END, H = 40.0, 0.002
N = int(round(T_END / H))

TRIVIAL_C = r"""
#include <string.h>
#include <stdlib.h>
#include "fmi2Functions.h"
#define NV 32
typedef struct { fmi2Real r[NV]; fmi2Integer i[NV]; } Inst;
const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean l, size_t n, const fmi2String cat[]) { return fmi2OK; }
fmi2Component fmi2Instantiate(fmi2String n, fmi2Type t, fmi2String g, fmi2String r,
    const fmi2CallbackFunctions* f, fmi2Boolean v, fmi2Boolean l) { return calloc(1, sizeof(Inst)); }
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean a, fmi2Real b, fmi2Real d, fmi2Boolean e, fmi2Real f) { return fmi2OK; }
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Inst* s = (Inst*)c; for (size_t k = 0; k < n; k++) v[k] = s->r[vr[k] % NV]; return fmi2OK; }
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Inst* s = (Inst*)c; for (size_t k = 0; k < n; k++) s->r[vr[k] % NV] = v[k]; return fmi2OK; }
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Inst* s = (Inst*)c; for (size_t k = 0; k < n; k++) v[k] = s->i[vr[k] % NV]; return fmi2OK; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Inst* s = (Inst*)c; for (size_t k = 0; k < n; k++) s->i[vr[k] % NV] = v[k]; return fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { return fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { return fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { return fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { return fmi2OK; }
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* s) { return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* s) { return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t* n) { return fmi2Error; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { return fmi2Error; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate* s) { return fmi2Error; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference a[], size_t b,
    const fmi2ValueReference d[], size_t e, const fmi2Real f[], fmi2Real g[]) { return fmi2Error; }
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]) { return fmi2Error; }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) { return fmi2Error; }
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean b) { return fmi2OK; }
fmi2Status fmi2CancelStep(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status* v) { return fmi2Error; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real* v) { return fmi2Error; }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer* v) { return fmi2Error; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean* v) { return fmi2Error; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String* v) { return fmi2Error; }
"""


def trivial_fmu(directory, identifier, names):
    """A Co-Simulation FMU named `identifier` with Real variables `names` (vr 0..) that does
    nothing; returns its path."""
    src = os.path.join(directory, identifier + ".c")
    with open(src, "w") as f:
        f.write(TRIVIAL_C)
    lib = os.path.join(directory, identifier + ".so")
    headers = os.path.join(os.path.dirname(fmpy.__file__), "c-code")
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-I", headers, "-o", lib, src], check=True)
    variables = "\n".join(
        '    <ScalarVariable name="%s" valueReference="%d" causality="%s" variability="continuous"><Real%s/></ScalarVariable>'
        % (n, i, c, ' start="0"' if c == "input" else "")
        for i, (n, c) in enumerate(names))
    outputs = "".join('<Unknown index="%d"/>' % (i + 1) for i, (_, c) in enumerate(names) if c == "output")
    xml = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="%s" guid="{%s}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="%s" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
%s
  </ModelVariables>
  <ModelStructure><Outputs>%s</Outputs></ModelStructure>
</fmiModelDescription>
""" % (identifier, uuid.uuid4(), identifier, variables, outputs)
    path = os.path.join(directory, identifier + ".fmu")
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("modelDescription.xml", xml)
        z.write(lib, "binaries/linux64/%s.so" % identifier)
    return path


class Loaded:
    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.unzip = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzip,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip, ignore_errors=True)


def fmpy_loop(controller_path, plant_path, params):
    """The loop shape of the native master, in fmpy; returns the seconds of the 20000 steps."""
    c = Loaded(controller_path, "controller")
    p = Loaded(plant_path, "plant")
    for s, kv in [(c, params.get("controller", {})), (p, params.get("plant", {}))]:
        for k, v in kv.items():
            s.fmu.setInteger([s.vr[k]], [int(v)])
        s.fmu.setupExperiment(startTime=0.0, stopTime=T_END)
    p_out = [p.vr["theta"], p.vr["theta_meas"], p.vr["omega"]]
    c_in = [c.vr["theta"], c.vr["omega"]]
    c_out = [c.vr[n] for n in ["u", "theta_d", "omega_d", "theta_hat", "omega_hat", "psi_hat", "s_hat"]]
    p_u = [p.vr["u"]]
    p.fmu.enterInitializationMode()
    p.fmu.exitInitializationMode()
    y = p.fmu.getReal(p_out)
    c.fmu.enterInitializationMode()
    c.fmu.setReal(c_in, [y[0], y[2]])
    c.fmu.exitInitializationMode()
    rows = []
    start = time.perf_counter()
    for k in range(N):
        t = k * H
        y = p.fmu.getReal(p_out)
        c.fmu.setReal(c_in, [y[0], y[2]])
        c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        o = c.fmu.getReal(c_out)
        p.fmu.setReal(p_u, o[:1])
        p.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        rows.append((t, o[1], y[0], o[0]))
    elapsed = time.perf_counter() - start
    c.close()
    p.close()
    return elapsed


def best(f, repeat):
    return min(f() for _ in range(repeat))


def main(repeat=3):
    print(native("bench", "--repeat", "5").rstrip())
    controller, plant = fmu_path("tsmcspo.fmu"), fmu_path("hydraulic_servo.fmu")
    with tempfile.TemporaryDirectory() as d:
        tc = trivial_fmu(d, "trivial_controller",
                         [("theta", "input"), ("omega", "input"), ("u", "output"), ("theta_d", "output"),
                          ("omega_d", "output"), ("theta_hat", "output"), ("omega_hat", "output"),
                          ("psi_hat", "output"), ("s_hat", "output")])
        tp = trivial_fmu(d, "trivial_plant",
                         [("u", "input"), ("theta", "output"), ("theta_meas", "output"), ("omega", "output")])
        floor = best(lambda: fmpy_loop(tc, tp, {}), repeat)
        real = best(lambda: fmpy_loop(controller, plant, section4("TSMCSPO")), repeat)
    print("fmpy %s, reduced plant, TSMCSPO: 40 s loop best of %d: %.3f s = %.0fx real time (%.1f us per step)"
          % (fmpy.__version__, repeat, real, T_END / real, real / N * 1e6))
    print("fmpy floor, same loop shape over two do-nothing C FMUs: %.3f s = %.0fx real time (%.1f us per step)"
          % (floor, T_END / floor, floor / N * 1e6))
    print("fmpy over the real FMUs / fmpy floor = %.3f (target <= 1.2)" % (real / floor))


if __name__ == "__main__":
    main()
