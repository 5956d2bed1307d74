"""The native master's per-step cost against the FMUs' own in-process cost.

1. `closed-loop bench`: the 40 s loop (20000 steps of 2 ms) in the native master (master/,
   through the `fmi` crate), best of 5, reduced and nonlinear plant;
2. the same FMU calls per step (plant getReal 3, controller setReal 2 + doStep + getReal 7,
   plant setReal 1 + doStep) from a minimal C harness that dlopens the two packed FMUs' binaries:
   what the FMUs themselves cost in process, with no master around them.

Target: master / harness <= 1.3. Run: .venv/bin/python benches/master_overhead.py
(after `cargo xtask fmu`).
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

from fmpy import extract, read_model_description

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "fmu-test"))
from loop_helpers import fmu_path, native  # noqa: E402

HARNESS_C = r"""
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "fmi2Functions.h"

typedef struct {
    fmi2InstantiateTYPE* instantiate; fmi2SetupExperimentTYPE* setup;
    fmi2EnterInitializationModeTYPE* enter; fmi2ExitInitializationModeTYPE* exit_init;
    fmi2SetRealTYPE* set_real; fmi2GetRealTYPE* get_real; fmi2SetIntegerTYPE* set_int;
    fmi2DoStepTYPE* do_step; fmi2TerminateTYPE* terminate; fmi2FreeInstanceTYPE* free_instance;
    fmi2Component c;
} Fmu;

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...) {
    if (s > fmi2Warning) fprintf(stderr, "%s: %s\n", n, m);
}
static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static void* sym(void* lib, const char* name) {
    void* f = dlsym(lib, name);
    if (!f) { fprintf(stderr, "missing %s\n", name); exit(2); }
    return f;
}

static void check(fmi2Status s, const char* what) {
    if (s != fmi2OK) { fprintf(stderr, "%s failed (%d)\n", what, s); exit(3); }
}

/* argv: so guid resources "i:vr=v,r:vr=v,..." */
static void load(Fmu* f, char** a, const char* name) {
    void* lib = dlopen(a[0], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); exit(2); }
    f->instantiate = sym(lib, "fmi2Instantiate"); f->setup = sym(lib, "fmi2SetupExperiment");
    f->enter = sym(lib, "fmi2EnterInitializationMode"); f->exit_init = sym(lib, "fmi2ExitInitializationMode");
    f->set_real = sym(lib, "fmi2SetReal"); f->get_real = sym(lib, "fmi2GetReal");
    f->set_int = sym(lib, "fmi2SetInteger"); f->do_step = sym(lib, "fmi2DoStep");
    f->terminate = sym(lib, "fmi2Terminate"); f->free_instance = sym(lib, "fmi2FreeInstance");
    f->c = f->instantiate(name, fmi2CoSimulation, a[1], a[2], &callbacks, fmi2False, fmi2False);
    if (!f->c) { fprintf(stderr, "instantiate %s failed\n", name); exit(3); }
    char* params = strdup(a[3]);
    for (char* p = strtok(params, ","); p; p = strtok(NULL, ",")) {
        fmi2ValueReference vr = (fmi2ValueReference)strtoul(p + 2, NULL, 10);
        const char* v = strchr(p, '=') + 1;
        if (p[0] == 'i') { fmi2Integer x = atoi(v); check(f->set_int(f->c, &vr, 1, &x), "setInteger"); }
        else { fmi2Real x = atof(v); check(f->set_real(f->c, &vr, 1, &x), "setReal"); }
    }
    free(params);
    check(f->setup(f->c, fmi2False, 0.0, 0.0, fmi2True, 40.0), "setupExperiment");
}

static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }

int main(int argc, char** argv) {
    /* argv: controller(4) plant(4) vrs: plant theta/theta_meas/omega/u, ctrl theta/omega, ctrl outs(7), encoder */
    double best = 1e9;
    for (int round = 0; round < 5; round++) {
        Fmu c, p;
        load(&c, argv + 1, "controller");
        load(&p, argv + 5, "plant");
        fmi2ValueReference p_out[3], p_u, c_in[2], c_out[7];
        for (int i = 0; i < 3; i++) p_out[i] = atoi(argv[9 + i]);
        p_u = atoi(argv[12]);
        for (int i = 0; i < 2; i++) c_in[i] = atoi(argv[13 + i]);
        for (int i = 0; i < 7; i++) c_out[i] = atoi(argv[15 + i]);
        int encoder = atoi(argv[22]);
        fmi2Real y[3], m[2], o[7];
        check(p.enter(p.c), "enter"); check(p.exit_init(p.c), "exit");
        check(p.get_real(p.c, p_out, 3, y), "getReal");
        check(c.enter(c.c), "enter");
        m[0] = encoder ? y[1] : y[0]; m[1] = y[2];
        check(c.set_real(c.c, c_in, 2, m), "setReal");
        check(c.exit_init(c.c), "exit");
        double start = now();
        for (int k = 0; k < 20000; k++) {
            double t = k * 0.002;
            check(p.get_real(p.c, p_out, 3, y), "getReal");
            m[0] = encoder ? y[1] : y[0]; m[1] = y[2];
            check(c.set_real(c.c, c_in, 2, m), "setReal");
            check(c.do_step(c.c, t, 0.002, fmi2True), "doStep");
            check(c.get_real(c.c, c_out, 7, o), "getReal");
            check(p.set_real(p.c, &p_u, 1, o), "setReal");
            check(p.do_step(p.c, t, 0.002, fmi2True), "doStep");
        }
        double dt = now() - start;
        if (dt < best) best = dt;
        c.terminate(c.c); p.terminate(p.c); c.free_instance(c.c); p.free_instance(p.c);
    }
    printf("%.9f\n", best);
    return 0;
}
"""


def unpacked(path, d):
    md = read_model_description(path)
    where = extract(path, os.path.join(d, md.coSimulation.modelIdentifier))
    so = os.path.join(where, "binaries", "linux64", md.coSimulation.modelIdentifier + ".so")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    start = {v.name: v.start for v in md.modelVariables}
    return md, so, "file://" + os.path.join(where, "resources"), vr, start


def params(vr, kv):
    return ",".join(f"{'i' if isinstance(v, int) else 'r'}:{vr[k]}={v!r}" for k, v in kv.items()) or "i:0=0"


ALTERNATIONS = 8  # master and harness take turns, the best of each counts (a shared machine)


def main():
    import fmpy
    native_us = None
    with tempfile.TemporaryDirectory() as d:
        c_md, c_so, c_res, c_vr, _ = unpacked(fmu_path("tsmcspo.fmu"), d)
        p_md, p_so, p_res, p_vr, p_start = unpacked(fmu_path("hydraulic_servo.fmu"), d)
        src, exe = os.path.join(d, "harness.c"), os.path.join(d, "harness")
        with open(src, "w") as f:
            f.write(HARNESS_C)
        headers = os.path.join(os.path.dirname(fmpy.__file__), "c-code")
        subprocess.run(["cc", "-O2", "-I", headers, "-o", exe, src, "-ldl"], check=True)
        theta_start = float(p_start["theta_start"])
        cases = [
            ("reduced plant, TSMCSPO", {"controller": 4, "reference": 1}, {"model": 1}, 0),
            ("nonlinear plant, TSMCSPO",
             {"controller": 4, "reference": 1, "theta_d0": theta_start, "lambda_d": 10.0,
              "u_max": 10.0, "switching": 2, "eps_c": 0.2, "gamma": 1.0, "J1": 2e-3, "D1": 8.0},
             {"model": 2}, 1),
        ]
        own = {}
        for _ in range(ALTERNATIONS):
            bench = native("bench", "--repeat", "5").rstrip()
            us = [float(x) for x in re.findall(r"\(([\d.]+) us per step\)", bench)]
            native_us = us if native_us is None else [min(a, b) for a, b in zip(native_us, us)]
            for label, cp, pp, encoder in cases:
                t = harness(exe, c_so, c_md, c_res, c_vr, cp, p_so, p_md, p_res, p_vr, pp, encoder)
                own[label] = min(own.get(label, t), t)
        for (label, *_), us in zip(cases, native_us):
            print(f"native master, {label}: {us:.3f} us per step; the FMUs' own calls from a C "
                  f"harness: {own[label]:.3f} us per step; master / harness = {us / own[label]:.2f} "
                  "(target <= 1.3)")
        shutil.rmtree(d, ignore_errors=True)


def harness(exe, c_so, c_md, c_res, c_vr, cp, p_so, p_md, p_res, p_vr, pp, encoder):
    """us per step of the C harness, best of its 5 rounds."""
    args = [exe, c_so, c_md.guid, c_res, params(c_vr, cp), p_so, p_md.guid, p_res,
            params(p_vr, pp)]
    args += [str(p_vr[n]) for n in ("theta", "theta_meas", "omega", "u")]
    args += [str(c_vr[n]) for n in ("theta", "omega", "u", "theta_d", "omega_d",
                                    "theta_hat", "omega_hat", "psi_hat", "s_hat")]
    args.append(str(encoder))
    best = float(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    return best / 20000 * 1e6


if __name__ == "__main__":
    main()
