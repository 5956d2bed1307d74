"""Closed-loop tuning of the controller's parameters on the user's plant (docs/tune.md).

A tune is a study (spec.py) with a `[tune]` section: the study's plant, scenario and
`[vary.grid]`/`[vary.sample]` plant samples stay as they are; the tuner searches the controller's
design variables so that the objective over those samples is smallest under the constraints.

```toml
[tune]
budget = 200            # trials, the start point included
batch = 8               # trials per generation (CMA-ES population), evaluated together
seed = 1                # the optimizer's seed: the same tune gives the same trials
patience = 8            # early stop: generations without a better feasible trial
objective = "max_error" # or "rms_error", or a weighted sum { max_error = 1.0, rms_error = 2.0 }
robust = "worst"        # over the plant samples: "worst", "mean", "p90", "p99", "pNN"
sigma0 = 0.25           # initial step of CMA-ES, in the unit range of every variable
reference_csv = "ref.csv"  # optional: t, theta_ref [, omega_ref, alpha_ref]; else Figure 6
[tune.variables]        # {} takes the range from the controller's variable table
J1 = { from = 1e-3, to = 1.0, log = true }
D1 = {}
switching = {}          # an integer selector: every value of its enumeration (or values = [...])
[tune.constraints]      # each at most this, in the worst plant sample
time_saturated = 0.5        # s at +-u_max in the window
sign_changes_per_s = 50.0   # 1/s
variation_per_s = 2000.0    # V/s, total variation of u
startup_error = 20.0        # deg, max |e| before the window (a load acting from t = 0)
```

The start point is the study's `[controller] parameters` (identify's recommendation when `cargo
xtask tune` runs identify first) over the controller FMU's start values; it is trial 0, so the
tuned controller is never worse than it. Ranges: a variable given as `{}` takes its row's min and
max from the controller FMU's modelDescription, narrowed to start/100 .. start*100 (geometric)
when the start value is > 0, because the table's ranges span orders of magnitude no loop uses.
`lambda_d` is kept within eq. 17's 1/(15 Ts) unless the user's range says otherwise; whatever
the ranges, a point the controller refuses (e.g. lambda_d·Ts > 1) is a trial with status
`refused`, not an error of the tune.

Method: CMA-ES (the `cma` package) in ask-tell form. Each variable is coded in [0, 1] (linear or
logarithmic); an integer selector's unit range is cut into as many equal cells as it has values.
A generation's trials are all evaluated, on as many workers as there are, then told in trial
order: the trials depend only on the seed and on the results, so the tune is the same serially
and on any cluster. The results are cached by a hash of each run (the study runner's journal),
which is how an interrupted tune resumes: replayed, it asks the same trials and finds their runs
done.
"""
import csv
import hashlib
import json
import math
import os
import sys
import time

import numpy as np

from . import spec, tasks
from .execute import (Progress, _client, _fmt, _shipped_by_value, batch_exe, load_done,
                      study_archive)

OBJECTIVES = ("max_error", "rms_error", "steady_state", "max_u", "time_saturated",
              "sign_changes_per_s", "variation_per_s")
CONSTRAINTS = ("time_saturated", "sign_changes_per_s", "variation_per_s", "max_u",
               "startup_error")
TUNE_KNOWN = {"budget", "batch", "seed", "patience", "objective", "robust", "sigma0",
              "variables", "constraints", "reference_csv"}
# The controller's parameters that are not design variables: the law and the reference are the
# scenario's, Ts the plant's communication step.
NOT_TUNABLE = {"controller", "reference", "Ts", "theta_d0", "u_max"}
# What a tuned controller.ssv never carries: the scenario's, not the controller's.
SCENARIO_PARAMETERS = {"reference", "theta_d0", "controller"}
# A penalty beyond any real objective: the optimizer learns to leave such points, and no such
# trial is ever chosen (the choice reads the status, not this number).
PENALTY = {"infeasible": 1e6, "unstable": 1e8, "refused": 1e9, "failed": 1e9}


def _variable_table(controller_fmu):
    """The controller's parameters by name: type, min, max, start and an enumeration's values."""
    from fmpy import read_model_description
    table = {}
    for v in read_model_description(controller_fmu).modelVariables:
        if v.causality != "parameter":
            continue
        declared = v.declaredType

        def bound(attr):
            x = getattr(v, attr, None)
            if x is None and declared is not None:
                x = getattr(declared, attr, None)
            return None if x is None else float(x)

        items = None
        if v.type == "Enumeration" and declared is not None:
            items = sorted(int(i.value) for i in declared.items)
        table[v.name] = {"integer": v.type in ("Integer", "Enumeration"), "min": bound("min"),
                         "max": bound("max"), "start": None if v.start is None else float(v.start),
                         "values": items}
    return table


class Variable:
    """One design variable: its coding in [0, 1] and back."""

    def __init__(self, name, given, row, start, relation_max=None):
        where = f"tune.variables.{name}"
        if not isinstance(given, dict):
            raise spec.StudyError(f"{where} = {given!r}: a table, {{}} for the variable table's "
                                  "range, {from, to[, log]} or {values = [...]}")
        unknown = set(given) - {"from", "to", "log", "values"}
        if unknown:
            raise spec.StudyError(f"{where}: unknown key(s) {sorted(unknown)}")
        self.name, self.integer = name, row["integer"]
        self.values = None
        if self.integer:
            if "values" in given:
                values = given["values"]
            elif row["values"] is not None:
                values = row["values"]
            elif row["min"] is not None and row["max"] is not None \
                    and row["max"] - row["min"] <= 50:
                values = list(range(int(row["min"]), int(row["max"]) + 1))
            else:
                raise spec.StudyError(f"{where}: an Integer without a small range: give values")
            if not values or not all(isinstance(x, int) and not isinstance(x, bool)
                                     for x in values):
                raise spec.StudyError(f"{where}.values = {values!r}: whole numbers")
            self.values = sorted(set(int(x) for x in values))
            if start is not None and int(start) not in self.values:
                self.values = sorted(self.values + [int(start)])
            self.lo, self.hi, self.log = 0.0, float(len(self.values)), False
            return
        if "values" in given:
            raise spec.StudyError(f"{where}: values = [...] is for integer selectors; "
                                  "a Real takes from, to")
        lo, hi = row["min"], row["max"]
        log = given.get("log")
        if "from" in given or "to" in given:
            if not {"from", "to"} <= set(given):
                raise spec.StudyError(f"{where}: from and to go together")
            lo = spec._number(given["from"], where + ".from")
            hi = spec._number(given["to"], where + ".to")
            # Beyond the declared range every trial there would be a refused one.
            if row["min"] is not None and lo < row["min"]:
                raise spec.StudyError(f"{where}.from = {lo!r} is below the controller's "
                                      f"declared min {row['min']!r}")
            if row["max"] is not None and hi > row["max"]:
                raise spec.StudyError(f"{where}.to = {hi!r} is above the controller's "
                                      f"declared max {row['max']!r}")
        else:
            if start is not None and start > 0:
                # The table's range spans orders of magnitude: a loop lives near its start.
                lo = max(lo if lo is not None else -math.inf, start / 100)
                hi = min(hi if hi is not None else math.inf, start * 100)
                log = True if log is None else log
            if relation_max is not None:
                hi = min(hi, relation_max)
        if lo is None or hi is None or not (math.isfinite(lo) and math.isfinite(hi)):
            raise spec.StudyError(f"{where}: the variable table gives no finite range: give "
                                  "from and to")
        if not lo < hi:
            raise spec.StudyError(f"{where}: from = {lo!r} must be < to = {hi!r}")
        log = bool(log) if log is not None else (lo > 0 and hi / lo > 100)
        if log and lo <= 0:
            raise spec.StudyError(f"{where}: log = true needs from > 0 (from = {lo!r})")
        if start is not None and not lo <= start <= hi:
            # The start point is trial 0 wherever it lies: the range reaches it.
            lo, hi = min(lo, start), max(hi, start)
        self.lo, self.hi, self.log = float(lo), float(hi), log

    def decode(self, z):
        z = min(max(float(z), 0.0), 1.0)
        if self.values is not None:
            return self.values[min(int(z * len(self.values)), len(self.values) - 1)]
        if self.log:
            return float(math.exp(math.log(self.lo) + z * (math.log(self.hi) - math.log(self.lo))))
        return float(self.lo + z * (self.hi - self.lo))

    def encode(self, x):
        if self.values is not None:
            return (self.values.index(int(x)) + 0.5) / len(self.values)
        if self.log:
            return (math.log(x) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (x - self.lo) / (self.hi - self.lo)

    def describe(self):
        if self.values is not None:
            return f"{self.name} in {self.values}"
        return f"{self.name} in [{self.lo:.6g}, {self.hi:.6g}]" + (" (log)" if self.log else "")


def _robust_of(text):
    if text in ("worst", "mean"):
        return text
    if isinstance(text, str) and text.startswith("p"):
        try:
            q = float(text[1:])
        except ValueError:
            q = None
        if q is not None and 0 < q <= 100:
            return text
    raise spec.StudyError(f"tune.robust = {text!r}: worst, mean or a percentile p90, p99, ...")


def aggregate(values, robust):
    """The robust objective of one trial over its plant samples."""
    v = np.asarray(values, dtype=float)
    if robust == "worst":
        return float(v.max())
    if robust == "mean":
        return float(v.mean())
    return float(np.percentile(v, float(robust[1:])))


class Tune:
    """A study with its [tune] section: the design variables, the objective, the constraints."""

    def __init__(self, path, data=None):
        if data is None:
            import tomllib
            try:
                with open(path, "rb") as f:
                    data = tomllib.load(f)
            except (OSError, tomllib.TOMLDecodeError) as e:
                raise spec.StudyError(f"{path}: {e}") from e
        data = dict(data)
        section = data.pop("tune", None)
        if not isinstance(section, dict):
            raise spec.StudyError(f"{path}: no [tune] section (the design variables and budget)")
        unknown = set(section) - TUNE_KNOWN
        if unknown:
            raise spec.StudyError(f"[tune]: unknown key(s) {sorted(unknown)}; known: "
                                  f"{sorted(TUNE_KNOWN)}")
        self.study = spec.Study(path, data)
        reference = section.get("reference_csv")
        if reference is not None:
            # Columns t, theta_ref [, omega_ref, alpha_ref] as loop --reference-csv; it ships to
            # the workers with the FMUs, and its bytes are part of every run's identity.
            full = os.path.abspath(os.path.join(os.path.dirname(self.study.path), reference))
            if not os.path.isfile(full):
                raise spec.StudyError(f"tune.reference_csv: {full} does not exist")
            self.study.fmus["reference"] = full
            self.study.digests["reference"] = spec._file_digest(full)
        if len(self.study.laws) != 1:
            raise spec.StudyError(f"study.laws = {self.study.laws}: a tune tunes one law")
        self.law = spec.LAWS[self.study.laws[0]]
        if any(name.startswith("controller.") for name in self.study.varied):
            raise spec.StudyError("a tune varies the plant only: the controller's parameters "
                                  "are its design variables")

        def whole(key, default, least):
            x = section.get(key, default)
            if not isinstance(x, int) or isinstance(x, bool) or x < least:
                raise spec.StudyError(f"tune.{key} = {x!r}: a whole number >= {least}")
            return x

        self.budget = whole("budget", 100, 1)
        self.batch = whole("batch", 8, 2)
        self.seed = whole("seed", 1, 0)
        self.patience = whole("patience", 8, 1)
        self.sigma0 = spec._number(section.get("sigma0", 0.25), "tune.sigma0")
        if not 0 < self.sigma0 <= 1:
            raise spec.StudyError(f"tune.sigma0 = {self.sigma0}: in (0, 1]")
        objective = section.get("objective", "max_error")
        self.weights = {objective: 1.0} if isinstance(objective, str) else objective
        if not isinstance(self.weights, dict) or not self.weights:
            raise spec.StudyError(f"tune.objective = {objective!r}: a metric or a weighted sum")
        for name, w in self.weights.items():
            if name not in OBJECTIVES:
                raise spec.StudyError(f"tune.objective: {name!r} is none of {list(OBJECTIVES)}")
            spec._number(w, f"tune.objective.{name}")
        self.robust = _robust_of(section.get("robust", "worst"))
        self.constraints = {}
        for name, limit in section.get("constraints", {}).items():
            if name not in CONSTRAINTS:
                raise spec.StudyError(f"tune.constraints: {name!r} is none of {list(CONSTRAINTS)}")
            self.constraints[name] = spec._number(limit, f"tune.constraints.{name}")

        table = _variable_table(self.study.fmus["controller"])
        self.start = {n: r["start"] for n, r in table.items() if r["start"] is not None}
        self.start.update(self.study.fixed["controller"])
        self.start["controller"] = self.law
        ts = float(self.start.get("Ts", 0.002))
        variables = section.get("variables", {})
        if not isinstance(variables, dict) or not variables:
            raise spec.StudyError("tune.variables: no design variable (e.g. J1 = {}, D1 = {})")
        self.variables = []
        for name, given in variables.items():
            if name not in table:
                raise spec.StudyError(f"tune.variables.{name}: the controller has no such "
                                      f"parameter; it has {sorted(table)}")
            if name in NOT_TUNABLE:
                raise spec.StudyError(f"tune.variables.{name}: not a design variable (the law, "
                                      "the reference, Ts and u_max are the scenario's)")
            relation = 1.0 / (15.0 * ts) if name == "lambda_d" else None  # eq. 17
            self.variables.append(Variable(name, given, table[name], self.start.get(name),
                                           relation))
        self.integers = {n for n, r in table.items() if r["integer"]}

    # --- trials -------------------------------------------------------------------------------

    def point(self, z):
        # zip stops at the variables: a one-variable tune's padding coordinate is read by none.
        return {v.name: v.decode(zi) for v, zi in zip(self.variables, z)}

    def start_point(self):
        """Trial 0: the start values themselves (not their coding decoded, which rounds)."""
        return {v.name: int(self.start[v.name]) if v.values is not None
                else float(self.start[v.name]) for v in self.variables}

    def start_z(self):
        z = [v.encode(self.start[v.name]) for v in self.variables]
        # CMA-ES (cma) works in two dimensions or more.
        return z + [0.5] * (2 - len(z))

    def runs_of(self, point):
        """The batch runs of one trial: the study's runs with the trial's controller values."""
        out = []
        for run in self.study.runs():
            batch = dict(run["batch"])
            batch["controller"] = {**batch["controller"], **point}
            identity = {"fmus": self.study.digests, **{k: v for k, v in batch.items()
                                                       if k not in ("id", "reference_csv")}}
            if self.study.mapping is not None:
                identity["mapping"] = self.study.mapping
            batch["id"] = hashlib.sha256(
                json.dumps(identity, sort_keys=True, allow_nan=False).encode()).hexdigest()[:20]
            if "reference" in self.study.fmus:
                batch["reference_csv"] = self.study.fmus["reference"]
            out.append(batch)
        return out

    def judge(self, results):
        """A trial's status, objective and constraint values from its runs' results."""
        # The controller's own refusal of a value or a relation (its instance is
        # `controller_<run id>`); any other failure of a run is the trial's failure.
        refused = [r for r in results if r["status"] == "fmu_error"
                   and "of `controller_" in r.get("message", "")
                   and "out of range" in r.get("message", "")]
        failed = [r for r in results if r["status"] == "fmu_error"]
        unstable = [r for r in results if r["status"] == "unstable"]
        figures = {}
        if not failed and not unstable:
            per_run = [sum(w * r[m] for m, w in self.weights.items()) for r in results]
            objective = aggregate(per_run, self.robust)
            figures = {"objective": objective,
                       "max_error": max(r["max_error"] for r in results),
                       "p99_max_error": aggregate([r["max_error"] for r in results], "p99"),
                       **{c: max(r[c] for r in results) for c in
                          ("rms_error", "max_u", "time_saturated", "sign_changes_per_s",
                           "variation_per_s", "startup_error")}}
            excess = sum(max(0.0, figures[c] - limit) / max(abs(limit), 1e-12)
                         for c, limit in self.constraints.items())
            if excess > 0:
                return "infeasible", PENALTY["infeasible"] * (1 + excess), figures, ""
            return "ok", objective, figures, ""
        if refused:
            return "refused", PENALTY["refused"], figures, refused[0]["message"]
        if failed:
            return "failed", PENALTY["failed"], figures, failed[0]["message"]
        share = len(unstable) / len(results)
        return "unstable", PENALTY["unstable"] * (1 + share), figures, unstable[0]["message"]


class Evaluator:
    """Runs lists of batch runs serially or on a Dask cluster, the study's way, through the
    journal: a run already in it is not run again."""

    def __init__(self, tune, out, workers, scheduler):
        self.tune, self.workers, self.scheduler = tune, workers, scheduler
        self.exe = batch_exe()
        if not os.path.exists(self.exe):
            raise FileNotFoundError(f"{self.exe} is missing: build it with "
                                    "`cargo build --release -p closed-loop` (cargo xtask tune does)")
        self.journal_path = os.path.join(out, "runs.jsonl")
        self.done = load_done(self.journal_path)
        self.log = open(self.journal_path, "a")
        self.client = self.cluster = self.plugin_name = self.server = None
        self.seconds = 0.0
        fmus = tune.study.fmus
        if workers != 0 or scheduler:
            self.shipped = _shipped_by_value(tasks)
            archive, key, files = study_archive(self.exe, fmus)
            self.plugin_name = f"tsmcspo-study-files-{key[:20]}"
            self.client, self.cluster = _client(workers or (os.cpu_count() or 1), scheduler)
            self.client.register_plugin(self.shipped["study_files_plugin"](key, archive, files),
                                        name=self.plugin_name)
            self.client.wait_for_workers(1, timeout=60)
            self.n_workers = len(self.client.scheduler_info()["workers"])
        else:
            self.n_workers = 0

    def run(self, runs):
        todo, seen = [], set()
        for r in runs:
            if r["id"] not in self.done and r["id"] not in seen:
                seen.add(r["id"])
                todo.append(r)
        start = time.monotonic()
        if todo:
            fmus, mapping = self.tune.study.fmus, self.tune.study.mapping
            if self.client is None:
                if self.server is None or not self.server.alive:
                    self.server = tasks.BatchServer(self.exe, fmus["controller"], fmus["plant"],
                                                    mapping, fmus.get("amplifier"))
                self._record(self.server.run(todo))
            else:
                from distributed import as_completed
                # One chunk per worker: smaller chunks would balance trials of unequal cost,
                # but on a machine whose cores the workers fill, the scheduler's own messages
                # then wait for a core (measured: 1-trial tasks lost ~15 ms each on 2 cores).
                # Each worker keeps a batch process with the FMUs loaded (tasks.BatchServer).
                size = max(1, math.ceil(len(todo) / max(self.n_workers, 1)))
                chunks = [todo[i:i + size] for i in range(0, len(todo), size)]
                futures = [self.client.submit(self.shipped["run_shipped_chunk"], self.plugin_name,
                                              c, mapping, pure=False, retries=1) for c in chunks]
                for future in as_completed(futures):
                    self._record(future.result())
                    future.release()
        self.seconds += time.monotonic() - start
        return [self.done[r["id"]] for r in runs]

    def _record(self, results):
        for r in results:
            r.pop("seconds", None)
            self.log.write(json.dumps(r, allow_nan=False) + "\n")
            self.done[r["id"]] = r
        self.log.flush()
        os.fsync(self.log.fileno())

    def close(self):
        self.log.close()
        if self.server is not None:
            self.server.close()
        if self.client is not None:
            try:
                self.client.unregister_worker_plugin(self.plugin_name)
            except Exception:  # a scheduler gone: nothing to drop
                pass
            self.client.close()
            if self.cluster is not None:
                self.cluster.close()


FIGURES = ["objective", "max_error", "p99_max_error", "rms_error", "max_u", "time_saturated",
           "sign_changes_per_s", "variation_per_s", "startup_error"]


def write_trials(tune, trials, path):
    names = [v.name for v in tune.variables]
    columns = ["trial", "generation"] + names + FIGURES + ["status", "message"]
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        for t in trials:
            w.writerow([_fmt(t.get(c, t["point"].get(c))) for c in columns])
    os.replace(tmp, path)


def write_ssv(path, parameters, integers, set_name="tuned"):
    """An SSP 1.0 parameter set in the form identify writes (closed-loop's mapping::write_ssv)."""
    from xml.sax.saxutils import quoteattr
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"'
             f' version="1.0" name={quoteattr(set_name)}>', "  <ssv:Parameters>"]
    for name, value in parameters.items():
        if name in integers:
            tag, text = "ssv:Integer", str(int(value))
        else:
            tag, text = "ssv:Real", repr(float(value))
        lines += [f"    <ssv:Parameter name={quoteattr(name)}>",
                  f'      <{tag} value="{text}"/>', "    </ssv:Parameter>"]
    lines += ["  </ssv:Parameters>", "</ssv:ParameterSet>", ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def tuned_parameters(tune, best):
    """controller.ssv's parameters: the study's controller parameters with the tuned values."""
    params = {k: v for k, v in tune.study.fixed["controller"].items()
              if k not in SCENARIO_PARAMETERS}
    params.update(best["point"])
    return params


def run_tune(tune, out, workers=None, scheduler=None, progress=True, on_generation=None,
             stats=None):
    """Tunes; returns the trials (dicts: trial, generation, point, status, objective, figures).

    workers: 0 runs serially in this process; N an embedded LocalCluster of N workers (default:
    the cores); scheduler: an existing Dask scheduler's address. on_generation(n_trials): after
    each generation is in the journal (tests interrupt there). stats receives trials, seconds
    (running trials only, not start-up) and workers.
    """
    import cma
    os.makedirs(out, exist_ok=True)
    evaluator = Evaluator(tune, out, 0 if (workers == 0 and not scheduler) else workers, scheduler)
    trials = []
    best = None
    bar = Progress(tune.budget, 0, progress)

    def evaluate(points, generation):
        nonlocal best
        runs = [tune.runs_of(p) for p in points]
        flat = evaluator.run([r for rs in runs for r in rs])
        k = 0
        values = []
        for p, rs in zip(points, runs):
            results = flat[k:k + len(rs)]
            k += len(rs)
            status, value, figures, message = tune.judge(results)
            trial = {"trial": len(trials), "generation": generation, "point": p,
                     "status": status, "message": message, **figures}
            trials.append(trial)
            values.append(value)
            if status == "ok" and (best is None or value < best["objective"]):
                best = trial
        bar.advance(len(points))
        if progress:
            shown = f"{best['objective']:.6g}" if best else "none feasible yet"
            print(f"  generation {generation}: {len(trials)} trials, best {shown}",
                  file=sys.stderr, flush=True)
        if on_generation:
            on_generation(len(trials))
        return values

    try:
        # Trial 0: the start point (identify's recommendation), so the tune is never worse.
        evaluate([tune.start_point()], 0)
        options = {"seed": tune.seed + 1, "popsize": tune.batch, "bounds": [0.0, 1.0],
                   "verbose": -9, "verb_log": 0, "verb_disp": 0, "tolx": 1e-6,
                   "tolfun": 1e-12, "tolflatfitness": 3}
        es = cma.CMAEvolutionStrategy(tune.start_z(), tune.sigma0, options)
        generation, stale, best_value = 0, 0, best["objective"] if best else math.inf
        while len(trials) < tune.budget and not es.stop():
            generation += 1
            zs = es.ask()
            zs = zs[:tune.budget - len(trials)]
            points = [tune.point(z) for z in zs]
            values = evaluate(points, generation)
            if len(zs) < tune.batch:
                break  # the budget's last, partial generation: nothing more to learn
            es.tell(zs, values)
            now = best["objective"] if best else math.inf
            stale = 0 if now < best_value * (1 - 1e-9) else stale + 1
            best_value = min(best_value, now)
            if stale >= tune.patience:
                if progress:
                    print(f"  early stop: {stale} generations without a better trial",
                          file=sys.stderr)
                break
    finally:
        evaluator.close()
    if stats is not None:
        stats.update(trials=len(trials), seconds=evaluator.seconds,
                     workers=evaluator.n_workers, runs=len(trials) * len(tune.study.runs()))
    write_trials(tune, trials, os.path.join(out, "trials.csv"))
    if best is None:
        raise RuntimeError(f"no trial of {len(trials)} is stable and within the constraints; "
                           f"every one is in {out}/trials.csv")
    write_ssv(os.path.join(out, "controller.ssv"), tuned_parameters(tune, best), tune.integers)
    return trials


def best_trial(trials):
    ok = [t for t in trials if t["status"] == "ok"]
    return min(ok, key=lambda t: (t["objective"], t["trial"])) if ok else None


def tune(spec_or_path, out, workers=None, scheduler=None, progress=True, report=True):
    """The tuner's entry point for scripts: `spec_or_path` is a study TOML's path or its parsed
    dict (relative paths then from the current folder), with a [tune] section; writes
    OUT/trials.csv, OUT/controller.ssv, OUT/runs.jsonl and (report=True) OUT/report.txt with
    its pictures; returns the trials."""
    if isinstance(spec_or_path, dict):
        t = Tune(os.path.join(os.getcwd(), "tune.toml"), spec_or_path)
    else:
        t = Tune(spec_or_path)
    trials = run_tune(t, out, workers, scheduler, progress)
    if report:
        from .tune_report import write_tune_report
        write_tune_report(t, trials, out)
    return trials
