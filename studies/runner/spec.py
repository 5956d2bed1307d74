"""A study file (TOML) and the list of runs it stands for.

```toml
[study]
name = "beta_mass"
laws = ["TSMCSPO", "SMCSPO"]        # every sample runs once per law (paired comparison)

[controller]                        # fmu defaults to target/fmu/tsmcspo.fmu
parameters = { reference = 1, u_max = 10.0, J1 = 1.240853e-2, D1 = 8.292013 }

[plant]                             # fmu defaults to target/fmu/hydraulic_servo.fmu
parameters = { model = 2 }
# fmu = "vendor.fmu" (relative to this file), or an SSP system: "vendor.ssp", a folder with
# SystemStructure.ssd, or an .ssd file; a system's parameters are named by their path
# ("plant.axis.valve.gain"). Another plant's connectors, in the command line's form:
# [plant.mapping]
# input = "command:80:2"            # NAME[:GAIN[:OFFSET]]: plant input = GAIN*u + OFFSET
# position = "axis.cylinder.x:2"    # NAME[:GAIN]: theta = GAIN*output
# velocity = "axis.cylinder.v:2"    # optional
# amplifier = "valve_amplifier.fmu" # optional: an amplifier card before a two-coil valve's
# coils = "axis.coil_a,axis.coil_b" #   coils (the command then goes to its u; its parameters
#                                   #   are "plant.amplifier.gain", ... in parameters and vary)
# substeps = 2                      # optional: the system's components step at h/2
# A wrapper (a system whose top holds a component `controller` beside the plant, e.g.
# fmu-test/vendor_plants/valve_cylinder_loop) says all this with its connections: give no
# [plant.mapping] but, optionally, substeps alone.

[scenario]
t_end = 40.0        # s
h = 0.002           # s, communication step
encoder = true      # feed theta_meas (else theta) back
window = [1.0, 25.0]  # s, where max error is taken
unstable_deg = 10.0   # |e| above this anywhere: unstable

[vary.grid]         # cartesian product
"plant.beta_e" = { from = 2e8, to = 2e9, n = 10 }          # linear; log = true: geometric
"plant.m_load" = { values = [5.0, 20.0, 60.0] }

[derived]           # parameters that follow others (+ - * / ** and numbers)
"plant.J_link" = "1.95 + plant.m_load * 0.45**2"

[vary.sample]       # Monte Carlo or Latin hypercube, reproducible from the seed
method = "monte_carlo"          # or "latin_hypercube"
n = 1000
seed = 2026
[vary.sample.parameters]
"plant.Ps" = { relative = 0.3 }                # uniform in nominal·(1 ± 0.3)
"plant.b" = { uniform = [1500.0, 2500.0] }
"plant.Ct" = { normal = [2e-13, 2e-14] }       # mean, standard deviation
```

The nominal value of a `relative` parameter is its value in the study's `parameters`, else the
FMU's start value (a system's: with its bindings; the amplifier card's: its own). Runs = laws × grid points × samples, in that nesting order; each run is
identified by a hash of everything that defines it (FMU files, parameters, scenario), which is
how an interrupted study resumes without recomputing what is done.
"""
import ast
import hashlib
import operator
import itertools
import json
import math
import os
import tomllib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

LAWS = {"SMC": 1, "SMCSPO": 2, "TSMC": 3, "TSMCSPO": 4}
SCENARIO_DEFAULTS = {"t_end": 40.0, "h": 0.002, "encoder": False, "window": [1.0, 25.0],
                     "unstable_deg": 10.0}
KNOWN = {
    # [tune]: the tuner's (tune.py); a study of a tune's file runs its start point.
    "": {"study", "controller", "plant", "scenario", "vary", "derived", "tune"},
    "study": {"name", "description", "laws"},
    "controller": {"fmu", "parameters"},
    "plant": {"fmu", "parameters", "mapping"},
    "scenario": set(SCENARIO_DEFAULTS),
    "vary": {"grid", "sample"},
    "vary.sample": {"method", "n", "seed", "parameters"},
}


class StudyError(ValueError):
    """A study file that cannot be run, with the reason naming the key and the value."""


def fmu_dir():
    return os.environ.get("TSMCSPO_FMU_DIR") or os.path.join(ROOT, "target", "fmu")


def _check_keys(table, where):
    unknown = set(table) - KNOWN[where]
    if unknown:
        raise StudyError(f"[{where or 'top level'}]: unknown key(s) {sorted(unknown)}; "
                         f"known: {sorted(KNOWN[where])}")


def _number(x, where):
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise StudyError(f"{where} = {x!r}: must be a finite number")
    return float(x)


def _grid_axis(name, spec):
    where = f"vary.grid.{name}"
    if isinstance(spec, list):
        spec = {"values": spec}
    if not isinstance(spec, dict):
        raise StudyError(f"{where} = {spec!r}: a list, {{values = [...]}} or {{from, to, n}}")
    if "values" in spec:
        values = [_number(v, where) for v in spec["values"]]
    elif {"from", "to", "n"} <= set(spec):
        a, b = _number(spec["from"], where + ".from"), _number(spec["to"], where + ".to")
        n = spec["n"]
        if not isinstance(n, int) or n < 1:
            raise StudyError(f"{where}.n = {n!r}: must be a whole number >= 1")
        if spec.get("log", False):
            if a <= 0 or b <= 0:
                raise StudyError(f"{where}: log = true needs from, to > 0")
            values = np.geomspace(a, b, n).tolist()
        else:
            values = np.linspace(a, b, n).tolist()
    else:
        raise StudyError(f"{where} = {spec!r}: needs values = [...] or from, to, n")
    if not values:
        raise StudyError(f"{where}: no values")
    return values


def _target(name, where):
    side, _, var = name.partition(".")
    if side not in ("controller", "plant") or not var:
        raise StudyError(f"{where}: `{name}` must be controller.NAME or plant.NAME")
    return side, var


def _sample(sample, nominal_of):
    """The sampled points (a list of dicts name -> value) of [vary.sample]."""
    _check_keys(sample, "vary.sample")
    method = sample.get("method", "monte_carlo")
    n, seed = sample.get("n"), sample.get("seed")
    if not isinstance(n, int) or n < 1:
        raise StudyError(f"vary.sample.n = {n!r}: must be a whole number >= 1")
    if not isinstance(seed, int) or seed < 0:
        raise StudyError(f"vary.sample.seed = {seed!r}: a whole number >= 0 (results depend on it)")
    params = sample.get("parameters", {})
    if not params:
        raise StudyError("vary.sample.parameters: no parameter to sample")
    names = list(params)
    if method == "monte_carlo":
        u = np.random.default_rng(seed).random((n, len(names)))
    elif method == "latin_hypercube":
        from scipy.stats import qmc
        try:
            sampler = qmc.LatinHypercube(d=len(names), rng=np.random.default_rng(seed))
        except TypeError:  # scipy < 1.15 names it seed
            sampler = qmc.LatinHypercube(d=len(names), seed=np.random.default_rng(seed))
        u = sampler.random(n)
    else:
        raise StudyError(f"vary.sample.method = {method!r}: monte_carlo or latin_hypercube")
    columns = []
    for j, name in enumerate(names):
        spec, where = params[name], f"vary.sample.parameters.{name}"
        _target(name, where)
        if not isinstance(spec, dict) or len(spec) != 1:
            raise StudyError(f"{where} = {spec!r}: one of {{relative = r}}, {{uniform = [a, b]}}, "
                             "{normal = [mean, sd]}")
        (kind, arg), = spec.items()
        if kind == "relative":
            r = _number(arg, where + ".relative")
            nominal = nominal_of(name)
            lo, hi = nominal * (1 - r), nominal * (1 + r)
            columns.append(lo + (hi - lo) * u[:, j])
        elif kind == "uniform" and isinstance(arg, list) and len(arg) == 2:
            lo, hi = (_number(a, where + ".uniform") for a in arg)
            columns.append(lo + (hi - lo) * u[:, j])
        elif kind == "normal" and isinstance(arg, list) and len(arg) == 2:
            from scipy.stats import norm
            mean, sd = (_number(a, where + ".normal") for a in arg)
            columns.append(norm.ppf(u[:, j], loc=mean, scale=sd))
        else:
            raise StudyError(f"{where} = {spec!r}: one of {{relative = r}}, {{uniform = [a, b]}}, "
                             "{normal = [mean, sd]}")
    return [{name: float(columns[j][i]) for j, name in enumerate(names)} for i in range(n)]


_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
        ast.Div: operator.truediv, ast.Pow: operator.pow, ast.USub: operator.neg,
        ast.UAdd: operator.pos}


def _expression(name, text):
    """A [derived] formula, checked once: numbers, side.NAME and + - * / **."""
    where = f"derived.{name}"
    try:
        tree = ast.parse(text, mode="eval")
    except (SyntaxError, TypeError) as e:
        raise StudyError(f"{where} = {text!r}: not a formula ({e})") from e

    def check(node):
        if isinstance(node, ast.Expression):
            return check(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                and node.value.id in ("controller", "plant"):
            return
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            check(node.left)
            check(node.right)
            return
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPS:
            check(node.operand)
            return
        raise StudyError(f"{where} = {text!r}: only numbers, controller.NAME, plant.NAME and "
                         "+ - * / ** are allowed")

    check(tree)
    return tree


def _evaluate(tree, params, where):
    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant):
            return float(node.value)
        if isinstance(node, ast.Attribute):
            side, var = node.value.id, node.attr
            if var not in params[side]:
                raise StudyError(f"{where}: {side}.{var} is neither fixed nor varied in the study")
            return float(params[side][var])
        if isinstance(node, ast.BinOp):
            return _OPS[type(node.op)](ev(node.left), ev(node.right))
        return _OPS[type(node.op)](ev(node.operand))

    try:
        value = ev(tree)
    except (ArithmeticError, ValueError) as e:
        raise StudyError(f"{where}: {e}") from e
    if not isinstance(value, float) or not math.isfinite(value):
        raise StudyError(f"{where} = {value!r}: not a finite number")
    return value


def is_system(path):
    """Whether the plant at `path` is an SSP system (an .ssp, an .ssd, or a folder)."""
    return os.path.isdir(path) or path.lower().endswith((".ssp", ".ssd"))


def system_folder(path):
    """The folder a system's files lie in: the folder itself, or an .ssd's folder (an .ssp is
    one file)."""
    return path if os.path.isdir(path) else os.path.dirname(path)


def _start_values(path, amplifier=None):
    """The start values of the plant at `path` by name; a system's with its bindings applied and,
    with the mapping's `amplifier` card, the card's as `amplifier.NAME`."""
    if is_system(path):
        # The system's own resolution (bindings at every level, qualified names) is the batch
        # command's: ask it rather than rebuild it here.
        import subprocess
        from .execute import batch_exe
        card = ["--amplifier", amplifier] if amplifier else []
        done = subprocess.run([batch_exe(), "--variables", path, *card], capture_output=True,
                              text=True, stdin=subprocess.DEVNULL)
        if done.returncode != 0:
            raise StudyError(f"{path}: {done.stderr.strip()}")
        return json.loads(done.stdout)
    from fmpy import read_model_description
    return {v.name: v.start for v in read_model_description(path).modelVariables}


def _file_digest(path):
    """sha256 of a file; of a system given as a folder or an .ssd, of every file of its folder
    (names and bytes, in sorted order)."""
    h = hashlib.sha256()
    if path.lower().endswith(".ssd") or os.path.isdir(path):
        h.update(os.path.basename(path).encode() + b"\0")
        for name, full in folder_files(system_folder(path)):
            h.update(name.encode() + b"\0")
            with open(full, "rb") as f:
                h.update(hashlib.sha256(f.read()).digest())
        return h.hexdigest()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def folder_files(folder):
    """(name relative to `folder` with / separators, full path) of every file under it, sorted."""
    out = []
    for here, dirs, files in os.walk(folder):
        dirs.sort()
        for f in files:
            full = os.path.join(here, f)
            out.append((os.path.relpath(full, folder).replace(os.sep, "/"), full))
    return sorted(out)


class Study:
    """A parsed study: its FMUs, its fixed parameters, scenario, and the expanded runs."""

    def __init__(self, path, data=None):
        self.path = os.path.abspath(path)
        if data is None:
            try:
                with open(path, "rb") as f:
                    data = tomllib.load(f)
            except (OSError, tomllib.TOMLDecodeError) as e:
                raise StudyError(f"{path}: {e}") from e
        _check_keys(data, "")
        for section in ("study", "controller", "plant", "scenario", "vary"):
            if not isinstance(data.get(section, {}), dict):
                raise StudyError(f"[{section}] must be a table")
            _check_keys(data.get(section, {}), section)
        study = data.get("study", {})
        self.name = study.get("name", os.path.splitext(os.path.basename(path))[0])
        self.description = study.get("description", "")
        self.laws = study.get("laws", ["TSMCSPO"])
        for law in self.laws:
            if law not in LAWS:
                raise StudyError(f"study.laws: unknown law {law!r}; one of {list(LAWS)}")
        here = os.path.dirname(self.path)
        self.fmus = {}
        for side, default in (("controller", "tsmcspo.fmu"), ("plant", "hydraulic_servo.fmu")):
            given = data.get(side, {}).get("fmu")
            fmu = os.path.join(here, given) if given else os.path.join(fmu_dir(), default)
            if not os.path.exists(fmu):
                hint = "" if given else " (run `cargo xtask fmu` first)"
                raise StudyError(f"{side}.fmu: {fmu} does not exist{hint}")
            self.fmus[side] = os.path.abspath(fmu)
        self.mapping = data.get("plant", {}).get("mapping") or None
        if self.mapping is not None:
            if not isinstance(self.mapping, dict):
                raise StudyError("[plant.mapping] must be a table")
            known = {"input", "position", "velocity", "amplifier", "coils", "substeps"}
            unknown = set(self.mapping) - known
            if unknown:
                raise StudyError(f"plant.mapping: unknown key(s) {sorted(unknown)}; "
                                 f"{', '.join(sorted(known))} are known")
            self.mapping = dict(self.mapping)
            if ("amplifier" in self.mapping) != ("coils" in self.mapping):
                raise StudyError("plant.mapping: amplifier and coils go together")
            # substeps alone: a wrapper's connections say the rest (closed-loop-batch checks).
            needed = () if set(self.mapping) == {"substeps"} else (
                ("input", "position") if "amplifier" not in self.mapping else ("position",))
            for key in needed:
                if key not in self.mapping:
                    raise StudyError(f"plant.mapping needs {key} = \"NAME[:GAIN...]\"")
            for key, value in self.mapping.items():
                if key == "substeps":
                    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                        raise StudyError(f"plant.mapping.substeps = {value!r}: a whole number >= 1")
                elif not isinstance(value, str) or not value:
                    raise StudyError(f"plant.mapping.{key} = {value!r}: a NAME[:GAIN[:OFFSET]] string")
            if "amplifier" in self.mapping:
                # The amplifier card's FMU ships to the workers as the FMUs do.
                amplifier = os.path.abspath(os.path.join(here, self.mapping.pop("amplifier")))
                if not os.path.exists(amplifier):
                    raise StudyError(f"plant.mapping.amplifier: {amplifier} does not exist")
                self.fmus["amplifier"] = amplifier
        self.fixed = {side: dict(data.get(side, {}).get("parameters", {}))
                      for side in ("controller", "plant")}
        for side, params in self.fixed.items():
            for k, v in params.items():
                _number(v, f"{side}.parameters.{k}")
            if side == "controller" and "controller" in params:
                raise StudyError("controller.parameters.controller: choose laws with study.laws")
        self.scenario = {**SCENARIO_DEFAULTS, **data.get("scenario", {})}
        for key in ("t_end", "h", "unstable_deg"):
            if _number(self.scenario[key], f"scenario.{key}") <= 0:
                raise StudyError(f"scenario.{key} = {self.scenario[key]!r}: must be > 0")
        if not isinstance(self.scenario["encoder"], bool):
            raise StudyError(f"scenario.encoder = {self.scenario['encoder']!r}: true or false")
        window = self.scenario["window"]
        if not isinstance(window, list) or len(window) != 2 \
                or _number(window[0], "scenario.window") >= _number(window[1], "scenario.window"):
            raise StudyError(f"scenario.window = {window!r}: [from, to] in s with from < to")
        vary = data.get("vary", {})
        self.grid = {name: _grid_axis(name, spec) for name, spec in vary.get("grid", {}).items()}
        self.log_axes = {name for name, spec in vary.get("grid", {}).items()
                         if isinstance(spec, dict) and spec.get("log", False)}
        for name in self.grid:
            _target(name, f"vary.grid.{name}")
        starts = {}

        def nominal_of(name):
            side, var = name.split(".", 1)
            if var in self.fixed[side]:
                return float(self.fixed[side][var])
            if side not in starts:
                card = self.fmus.get("amplifier") if side == "plant" else None
                starts[side] = _start_values(self.fmus[side], card)
            if var not in starts[side]:
                raise StudyError(f"{name}: {os.path.basename(self.fmus[side])} has no such variable")
            return float(starts[side][var])

        self.samples = _sample(vary["sample"], nominal_of) if "sample" in vary else [{}]
        self.sampled = list(vary.get("sample", {}).get("parameters", {}))
        self.varied = list(self.grid) + self.sampled
        if "controller.controller" in self.varied:
            raise StudyError("controller.controller cannot be varied: use study.laws")
        if len(set(self.varied)) != len(self.varied):
            raise StudyError("a parameter is both in vary.grid and vary.sample")
        self.derived = {}
        for name, text in data.get("derived", {}).items():
            _target(name, f"derived.{name}")
            if name in self.varied:
                raise StudyError(f"derived.{name}: it is varied too")
            self.derived[name] = _expression(name, text)
        self.digests = {side: _file_digest(p) for side, p in self.fmus.items()}

    def runs(self):
        """Every run, in study order: dicts with index, law, varied values and the batch input."""
        out = []
        grid_points = [dict(zip(self.grid, combo))
                       for combo in itertools.product(*self.grid.values())]
        for law in self.laws:
            for point in grid_points:
                for sample in self.samples:
                    varied = {**point, **sample}
                    params = {side: dict(self.fixed[side]) for side in ("controller", "plant")}
                    params["controller"]["controller"] = LAWS[law]
                    for name, value in varied.items():
                        side, var = name.split(".", 1)
                        params[side][var] = value
                    for name, tree in self.derived.items():
                        side, var = name.split(".", 1)
                        varied[name] = _evaluate(tree, params, f"derived.{name}")
                        params[side][var] = varied[name]
                    batch = {
                        "h": float(self.scenario["h"]), "t_end": float(self.scenario["t_end"]),
                        "encoder": bool(self.scenario["encoder"]),
                        "window": [float(w) for w in self.scenario["window"]],
                        "unstable_deg": float(self.scenario["unstable_deg"]),
                        "controller": params["controller"], "plant": params["plant"],
                    }
                    identity = {"fmus": self.digests, **batch}
                    if self.mapping is not None:
                        identity["mapping"] = self.mapping
                    key = json.dumps(identity, sort_keys=True, allow_nan=False)
                    batch["id"] = hashlib.sha256(key.encode()).hexdigest()[:20]
                    out.append({"index": len(out), "law": law, "varied": varied, "batch": batch})
        return out
