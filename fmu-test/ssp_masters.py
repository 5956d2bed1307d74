"""The closed loop in two independent SSP masters from PyPI, each in a child process:
OSP libcosim (`libcosimpy`, FMI 2.0) aborts the whole process (C++ terminate) when an FMU
returns an error, and a test must report that as a failure, not die with it.

    python ssp_masters.py libcosim SSP_FILE --out OUT.npz [--integer NAME=VALUE ...] [--plant NAME]
    python ssp_masters.py ecos SSP_FILE --out OUT.npz [--integer NAME=VALUE ...] [--parameter-set NAME] [--plant NAME]
    python ssp_masters.py ecos-fmus CONTROLLER.fmu PLANT.fmu --out OUT.npz [--integer NAME=VALUE ...]

Each runs 40 s (or --t-end) at h = 2 ms and writes, per step k, the controller's `e`
(theta - theta_d at its sample t_k), `u` and `theta_d`, and the plant's `theta` (of the
component `--plant`, default `servo`), as the master reports them after its step k, under the
shipped loops' component names (`tsmcspo`, `servo`). `--integer tsmcspo.controller=1` sets an
Integer through the master's own API before initialization: libcosim `integer_initial_value`,
Ecos `set_integer` (Ecos addresses variables as `component::name`)."""
import argparse
import os
import sys
import tempfile
import zipfile

import numpy as np

from loop_helpers import SSP_CONTROLLER as CONTROLLER, SSP_PLANT as PLANT

H = 0.002


def observed(plant):
    return [(CONTROLLER, "e"), (CONTROLLER, "u"), (CONTROLLER, "theta_d"), (plant, "theta")]


def libcosim(ssp, integers, t_end, h, plant=PLANT):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    with tempfile.TemporaryDirectory() as d:
        # libcosim reads the extracted SSP's SystemStructure.ssd; its step is in nanoseconds.
        with zipfile.ZipFile(ssp) as z:
            z.extractall(d)
        execution = CosimExecution.from_ssp_file(os.path.join(d, "SystemStructure.ssd"),
                                                 step_size=int(round(h * 1e9)))
        observer = CosimObserver.create_last_value()
        execution.add_observer(observer)
        components = {CONTROLLER, plant} | {name.split(".", 1)[0] for name, _ in integers}
        index = {c: execution.slave_index_from_instance_name(c) for c in components}
        refs = {c: {v.name.decode(): v.reference for v in execution.slave_variables(i)}
                for c, i in index.items()}
        for name, value in integers:
            component, variable = name.split(".", 1)
            assert execution.integer_initial_value(index[component], refs[component][variable], value), name
        n = int(round(t_end / h))
        out = np.empty((n, 4))
        for k in range(n):
            assert execution.step(), f"libcosim step {k} failed"
            for j, (c, v) in enumerate(observed(plant)):
                out[k, j] = observer.last_real_values(index[c], [refs[c][v]])[0]
        return out


def ecos_run(sim, integers, t_end, h, parameter_set, plant=PLANT):
    for name, value in integers:
        component, variable = name.split(".", 1)
        sim.set_integer(f"{component}::{variable}", value)
    sim.init(parameter_set=parameter_set)
    n = int(round(t_end / h))
    out = np.empty((n, 4))
    for k in range(n):
        sim.step()
        for j, (c, v) in enumerate(observed(plant)):
            out[k, j] = sim.get_real(f"{c}::{v}")
    sim.terminate()
    return out


def ecos(ssp, integers, t_end, h, parameter_set, plant=PLANT):
    from ecospy import EcosSimulation

    sim = EcosSimulation(step_size=h, ssp_path=ssp)
    try:
        return ecos_run(sim, integers, t_end, h, parameter_set, plant)
    finally:
        sim.free()


def ecos_fmus(controller, plant, integers, t_end, h):
    """The loop of INTERFACE.md built with Ecos's own structure API (any FMI version), its
    components named as in the shipped loop."""
    from ecospy import EcosSimulation, EcosSimulationStructure

    structure = EcosSimulationStructure()
    structure.add_model(CONTROLLER, controller)
    structure.add_model(PLANT, plant)
    for source, sink in [("theta", "theta"), ("omega", "omega")]:
        structure.make_real_connection(f"{PLANT}::{source}", f"{CONTROLLER}::{sink}")
    structure.make_real_connection(f"{CONTROLLER}::u", f"{PLANT}::u")
    sim = EcosSimulation(step_size=h, structure=structure)
    try:
        return ecos_run(sim, integers, t_end, h, None)
    finally:
        sim.free()


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("master", choices=["libcosim", "ecos", "ecos-fmus"])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--integer", action="append", default=[])
    ap.add_argument("--parameter-set")
    ap.add_argument("--out", required=True)
    ap.add_argument("--t-end", type=float, default=40.0)
    ap.add_argument("--plant", default=PLANT, help="the component whose theta is observed")
    a = ap.parse_args(argv)
    integers = [(s.split("=")[0], int(s.split("=")[1])) for s in a.integer]
    inputs = a.paths
    if a.master == "libcosim":
        data = libcosim(inputs[0], integers, a.t_end, H, a.plant)
    elif a.master == "ecos":
        data = ecos(inputs[0], integers, a.t_end, H, a.parameter_set, a.plant)
    else:
        data = ecos_fmus(inputs[0], inputs[1], integers, a.t_end, H)
    np.savez(a.out, **{f"{c}.{v}": data[:, j] for j, (c, v) in enumerate(observed(a.plant))})


if __name__ == "__main__":
    main(sys.argv[1:])
