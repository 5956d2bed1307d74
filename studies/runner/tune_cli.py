"""`cargo xtask tune`: a study TOML with a [tune] section, or a plant in the command line's forms.

    python -m runner.tune_cli STUDY.toml --out DIR [--workers N] [--scheduler tcp://HOST:PORT]
    python -m runner.tune_cli --plant PLANT [--input ... --position ... --velocity ...
        --amplifier FMU --coils A,B --substeps N --step H --param NAME=VALUE --model N]
        [--controller-params FILE.ssv | --offset U0 --amplitude A] [--reference-csv FILE.csv]
        [--tune J1,D1,...] [--range NAME=LO:HI ...] [--budget N] ... --out DIR

With a plant and no --controller-params, `closed-loop identify` runs first (into DIR/identify)
and its recommendation, as `loop` applies it, is the start point.
"""
import argparse
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

from .execute import batch_exe
from .spec import StudyError
from .tune import Tune, run_tune

# The parameters `loop` gives the controller before identify's (plant_loop.rs): the start point
# of a tune from flags is the loop a user gets.
LOOP_DEFAULTS = {"reference": 1, "switching": 2, "eps_c": 0.2, "gamma": 1.0}
PLANT_FLAGS = ("input", "position", "velocity", "amplifier", "coils", "substeps", "step", "model")


def closed_loop_exe():
    return os.path.join(os.path.dirname(batch_exe()), "closed-loop")


def read_ssv(path):
    """name -> number of an SSP parameter set (Real as float, Integer as int)."""
    out = {}
    ns = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
    for p in ET.parse(path).getroot().iter(ns + "Parameter"):
        for child in p:
            tag = child.tag.replace(ns, "")
            if tag == "Real":
                out[p.get("name")] = float(child.get("value"))
            elif tag in ("Integer", "Enumeration", "Boolean"):
                out[p.get("name")] = int(child.get("value"))
    return out


def plant_flags(a):
    flags = ["--plant", a.plant]
    for key in PLANT_FLAGS:
        value = getattr(a, key)
        if value is not None:
            flags += [f"--{key}", str(value)]
    for p in a.param:
        flags += ["--param", p]
    return flags


def spec_of_flags(a):
    """The tune's study dict from the plant flags (identify first when no parameters given)."""
    ssv = a.controller_params
    if ssv is None:
        where = os.path.join(a.out, "identify")
        cmd = [closed_loop_exe(), "identify", *plant_flags(a), "--out", where]
        if a.offset is not None:
            cmd += ["--offset", str(a.offset)]
        if a.amplitude is not None:
            cmd += ["--amplitude", str(a.amplitude)]
        print("tune: identifying the plant first: " + " ".join(cmd), file=sys.stderr)
        done = subprocess.run(cmd, stdin=subprocess.DEVNULL)
        if done.returncode != 0:
            raise StudyError("identify failed, so there is no start point: give "
                             "--controller-params or the flags identify needs")
        ssv = os.path.join(where, "controller.ssv")
    controller = {**LOOP_DEFAULTS, **read_ssv(ssv)}
    h = a.step if a.step is not None else controller.get("Ts", 0.002)
    plant_params = {}
    for p in a.param:
        name, _, value = p.partition("=")
        try:
            plant_params[name] = float(value)
        except ValueError:
            raise StudyError(f"--param {p}: NAME=NUMBER") from None
    if a.model is not None:
        plant_params["model"] = a.model
    mapping = {k: getattr(a, k) for k in ("input", "position", "velocity", "coils", "substeps")
               if getattr(a, k) is not None}
    if a.amplifier is not None:
        mapping["amplifier"] = os.path.abspath(a.amplifier)
    window_end = min(25.0, a.t_end)
    variables = {}
    for name in (a.tune or "J1,D1,lambda_d,gamma").split(","):
        variables[name.strip()] = {}
    for r in a.range:
        name, _, span = r.partition("=")
        lo, _, hi = span.partition(":")
        try:
            variables[name] = {"from": float(lo), "to": float(hi)}
        except ValueError:
            raise StudyError(f"--range {r}: NAME=LOW:HIGH") from None
    tune = {"budget": a.budget, "batch": a.batch, "seed": a.seed, "patience": a.patience,
            "objective": a.objective, "robust": a.robust, "variables": variables,
            "constraints": {k: v for k, v in (("time_saturated", a.max_saturated),
                                              ("sign_changes_per_s", a.max_sign_changes),
                                              ("variation_per_s", a.max_variation))
                            if v is not None}}
    if a.reference_csv:
        tune["reference_csv"] = os.path.abspath(a.reference_csv)
    name = os.path.splitext(os.path.basename(os.path.normpath(a.plant)))[0]
    data = {"study": {"name": f"tune_{name}", "laws": [a.law]},
            "controller": {"parameters": controller},
            "plant": {"fmu": os.path.abspath(a.plant), "parameters": plant_params},
            "scenario": {"t_end": a.t_end, "h": h, "encoder": False,
                         "window": [1.0, window_end], "unstable_deg": a.unstable_deg},
            "tune": tune}
    if mapping:
        data["plant"]["mapping"] = mapping
    return data


def main(argv=None):
    p = argparse.ArgumentParser(prog="cargo xtask tune", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("study", nargs="?", help="a study file (TOML) with a [tune] section")
    p.add_argument("--out", required=True, help="directory of trials.csv, controller.ssv, report")
    p.add_argument("--workers", type=int, default=None,
                   help="LocalCluster workers (default: the cores); 0 runs serially without Dask")
    p.add_argument("--scheduler", help="address tcp://HOST:PORT of an existing Dask scheduler")
    p.add_argument("--no-plots", action="store_true")
    g = p.add_argument_group("a plant instead of a study (the forms identify and loop take)")
    g.add_argument("--plant")
    for key in ("input", "position", "velocity", "amplifier", "coils"):
        g.add_argument(f"--{key}")
    g.add_argument("--substeps", type=int)
    g.add_argument("--step", type=float)
    g.add_argument("--model", type=int)
    g.add_argument("--param", action="append", default=[])
    g.add_argument("--offset", type=float, help="identify's --offset")
    g.add_argument("--amplitude", type=float, help="identify's --amplitude")
    g.add_argument("--controller-params", help="the start point (.ssv); else identify's")
    g.add_argument("--reference-csv")
    g.add_argument("--law", default="TSMCSPO")
    g.add_argument("--t-end", type=float, default=40.0)
    g.add_argument("--unstable-deg", type=float, default=10.0)
    g.add_argument("--tune", help="design variables, comma-separated (default J1,D1,lambda_d,gamma)")
    g.add_argument("--range", action="append", default=[], help="NAME=LOW:HIGH (repeatable)")
    g.add_argument("--budget", type=int, default=100)
    g.add_argument("--batch", type=int, default=8)
    g.add_argument("--seed", type=int, default=1)
    g.add_argument("--patience", type=int, default=8)
    g.add_argument("--objective", default="max_error")
    g.add_argument("--robust", default="worst")
    g.add_argument("--max-saturated", type=float, help="s at +-u_max, at most")
    g.add_argument("--max-sign-changes", type=float, help="sign changes of u per s, at most")
    g.add_argument("--max-variation", type=float, help="total variation of u per s, at most")
    a = p.parse_args(argv)
    if (a.study is None) == (a.plant is None):
        p.error("give a study TOML with [tune], or --plant with its mapping (not both)")
    if a.workers is not None and a.workers < 0:
        p.error(f"--workers {a.workers}: must be >= 0")
    try:
        os.makedirs(a.out, exist_ok=True)
        tune = Tune(a.study) if a.study else Tune(os.path.join(os.getcwd(), "tune.toml"),
                                                   spec_of_flags(a))
        print(f"tune {tune.study.name}: up to {tune.budget} trials x {len(tune.study.runs())} "
              f"plant sample(s); " + "; ".join(v.describe() for v in tune.variables),
              file=sys.stderr)
        trials = run_tune(tune, a.out, workers=a.workers, scheduler=a.scheduler)
        from .tune_report import write_tune_report
        print(write_tune_report(tune, trials, a.out, plots=not a.no_plots), end="")
        print(f"tuned parameters: {os.path.join(a.out, 'controller.ssv')}")
    except (StudyError, FileNotFoundError) as e:
        print(f"tune: {e}", file=sys.stderr)
        return 2
    except (OSError, RuntimeError) as e:
        print(f"tune: {e}; finished runs are in {a.out}/runs.jsonl", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"\ntune interrupted; finished runs are in {a.out}/runs.jsonl, the same command "
              "resumes", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
