"""The Python API: the command line's commands as functions, their results as objects.

Each function runs the command line's own binary (or, for studies and tunes, its runner) and
reads the files it wrote, so a result is the command line's to the byte.
"""
from __future__ import annotations

import functools
import io
import math
import os
import re
import shutil
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Union

from . import _commands
from ._commands import FMU_DIR, TsmcspoError

if TYPE_CHECKING:
    import pandas
    from matplotlib.figure import Figure

PathLike = Union[str, "os.PathLike[str]"]
Number = Union[int, float]

STANDARDS = {"2.0": FMU_DIR, "3.0": FMU_DIR / "fmi3"}


def fmu_path(name: str, standard: str = "2.0") -> Path:
    """The packed FMU `name` (modelIdentifier: tsmcspo, hydraulic_servo, valve_amplifier,
    hydraulic_servo_valve, hydraulic_servo_cylinder; tsmcspo_clocked for FMI 3.0) of FMI
    `standard` "2.0" or "3.0", as `cargo xtask fmu` packs it (linux64 and win64; FMI 3.0 also
    aarch64-linux). `fmpy.simulate_fmu(fmu_path("hydraulic_servo"))` runs it."""
    folder = STANDARDS.get(str(standard))
    if folder is None:
        raise ValueError(f"standard={standard!r}: one of {sorted(STANDARDS)}")
    return _packed(folder, name, ".fmu", f"FMI {standard} FMU")


def ssp_path(name: str) -> Path:
    """The packed SSP `name` (hydraulic_servo_tsmcspo: the loop; hydraulic_servo_split: the plant
    as valve + cylinder; hydraulic_servo_split_tsmcspo)."""
    return _packed(FMU_DIR, name, ".ssp", "SSP")


def _packed(folder: Path, name: str, suffix: str, what: str) -> Path:
    path = folder / f"{name}{suffix}"
    if not path.is_file():
        known = sorted(p.stem for p in folder.glob("*" + suffix))
        raise ValueError(f"no {what} {name!r}; the wheel has {', '.join(known)}")
    return path


def _number(x: Number) -> str:
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise TypeError(f"{x!r}: a number")
    return repr(x) if isinstance(x, float) else str(x)


def _plant_flags(plant: PathLike | None, ssd: PathLike | None, input: str | None,
                 position: str | None, velocity: str | None, amplifier: PathLike | None,
                 coils: str | None, substeps: int | None, step: float | None,
                 params: Mapping[str, Number] | None, model: int | None) -> list[str]:
    """The command line's plant options, in its names; None leaves the command's default."""
    # FLAG=VALUE: a value that starts with '-' (an offset, a negative gain) stays a value.
    flags: list[str] = []
    for flag, value in (("--ssd", ssd), ("--plant", plant), ("--input", input),
                        ("--position", position), ("--velocity", velocity),
                        ("--amplifier", amplifier), ("--coils", coils)):
        if value is not None:
            flags.append(f"{flag}={os.fspath(value)}")
    for flag, number in (("--substeps", substeps), ("--step", step), ("--model", model)):
        if number is not None:
            flags.append(f"{flag}={_number(number)}")
    for name, value in (params or {}).items():
        flags.append(f"--param={name}={_number(value)}")
    return flags


def _excitation_flags(amplitude: float | None, offset: float | None, kp: float | None,
                      duration: float | None) -> list[str]:
    return [f"{flag}={_number(value)}"
            for flag, value in (("--amplitude", amplitude), ("--offset", offset), ("--kp", kp),
                                ("--duration", duration))
            if value is not None]


class _Output:
    """The folder a command writes into: the user's, or a temporary one removed once read."""

    def __init__(self, out: PathLike | None, prefix: str) -> None:
        self.given = Path(out) if out is not None else None
        self.path = self.given or Path(tempfile.mkdtemp(prefix=prefix))

    def __enter__(self) -> "_Output":
        return self

    def __exit__(self, *exc: object) -> None:
        if self.given is None:
            shutil.rmtree(self.path, ignore_errors=True)


def write_ssv(ssv: bytes, path: PathLike) -> Path:
    """Writes an .ssv's bytes to `path` (a file, or a folder to hold controller.ssv)."""
    path = Path(path)
    if path.is_dir():
        path = path / "controller.ssv"
    path.write_bytes(ssv)
    return path


def _read_ssv(text: str) -> dict[str, Number]:
    """The parameters of an .ssv (ssv:Real and ssv:Integer values), in file order."""
    params: dict[str, Number] = {}
    for p in ET.fromstring(text).iter("{http://ssp-standard.org/SSP1/SystemStructureParameterValues}Parameter"):
        for value in p:
            tag = value.tag.rsplit("}", 1)[-1]
            if tag == "Real":
                params[p.attrib["name"]] = float(value.attrib["value"])
            elif tag == "Integer":
                params[p.attrib["name"]] = int(value.attrib["value"])
    return params


@dataclass
class Identified:
    """What `identify` recommends: `parameters` (J1, D1, D1_retract, u_max, lambda_d, u_db, ...,
    as in controller.ssv), `report` (identified.txt), `stdout` (what the command printed) and
    `ssv`, controller.ssv's bytes as the command wrote them."""

    parameters: dict[str, Number]
    report: str
    stdout: str
    ssv: bytes

    @property
    def J1(self) -> float:
        return float(self.parameters["J1"])

    @property
    def D1(self) -> float:
        return float(self.parameters["D1"])

    def write_ssv(self, path: PathLike) -> Path:
        """Writes controller.ssv (the command line's bytes) to `path` (a file, or a folder to
        hold controller.ssv); returns the file's path. `loop(controller_params=...)` takes it."""
        return write_ssv(self.ssv, path)

    def figure(self) -> "Figure":
        """The identified model of eq. 32 (J1*alpha + D1*omega = u, without Psi): its velocity's
        response to a 1 V step, omega(t) = (1 - exp(-t*D1/J1))/D1."""
        import numpy as np
        from matplotlib.figure import Figure

        tau = self.J1 / self.D1
        t = np.linspace(0.0, 5.0 * tau, 200)
        fig = Figure(figsize=(6, 3.5))
        ax = fig.add_subplot()
        ax.plot(t, (1.0 - np.exp(-t / tau)) / self.D1)
        ax.set(xlabel="t [s]", ylabel="omega [rad/s]",
               title=f"identified eq. 32 model, 1 V step: J1 = {self.J1:.4g}, D1 = {self.D1:.4g}")
        ax.grid(True)
        fig.tight_layout()
        return fig


def identify(plant: PathLike | None = None, *, ssd: PathLike | None = None,
             input: str | None = None, position: str | None = None,
             velocity: str | None = None, amplifier: PathLike | None = None,
             coils: str | None = None, substeps: int | None = None, step: float | None = None,
             params: Mapping[str, Number] | None = None, model: int | None = None,
             amplitude: float | None = None, offset: float | None = None,
             kp: float | None = None, duration: float | None = None,
             out: PathLike | None = None, echo: bool = False) -> Identified:
    """`closed-loop identify`: J1, D1 (and D1_retract, the dead band) of the plant through the
    mapping, and the controller's recommended parameters.

    plant: an FMU, an .ssp, a system folder or an .ssd (or ssd= the mapping's .ssd);
    input="NAME[:GAIN[:OFFSET]]", position="NAME[:GAIN]", velocity="NAME[:GAIN]": the mapping
    (for an FMU); params={"NAME": value}: start values; amplitude, offset, kp, duration: the
    excitation (V, V, V/rad, s). out: also keep identified.txt and controller.ssv there.
    echo: print what the command prints. A refusal raises TsmcspoError with its reason.

    An FMU that pythonfmu exported gets this Python's libpython preloaded.
    """
    args = ["identify", *_plant_flags(plant, ssd, input, position, velocity, amplifier, coils,
                                      substeps, step, params, model),
            *_excitation_flags(amplitude, offset, kp, duration)]
    with _Output(out, "tsmcspo-identify-") as folder:
        stdout = _commands.run("closed-loop", [*args, "--out", str(folder.path)],
                               env=_commands.plant_environment(plant), echo=echo)
        ssv = (folder.path / "controller.ssv").read_bytes()
        report = (folder.path / "identified.txt").read_text()
    return Identified(_read_ssv(ssv.decode()), report, stdout, ssv)


# metrics.txt's first line: "LAW on PLANT: max error 1-W s X deg at T s (start-up X deg), steady
# state X deg, undershoot X deg, settling T s, max |u| X V of u_max X".
_NUMBER = r"([-+]?(?:\d+(?:\.\d*)?(?:[eE][-+]?\d+)?|inf|NaN))"
_METRICS = re.compile(
    rf"max error 1-{_NUMBER} s {_NUMBER} deg at {_NUMBER} s \(start-up {_NUMBER} deg\), "
    rf"steady state {_NUMBER} deg, undershoot {_NUMBER} deg, settling {_NUMBER} s, "
    rf"max \|u\| {_NUMBER} V of u_max {_NUMBER}")
METRIC_NAMES = ("window_end", "max_error", "t_max_error", "startup", "steady_state",
                "undershoot", "settling_time", "max_u", "u_max")


def parse_metrics(text: str) -> dict[str, float]:
    """The numbers of metrics.txt's first line by name (degrees, seconds, volts: as printed)."""
    found = _METRICS.search(text)
    if found is None:
        raise TsmcspoError(f"metrics.txt in a form this package does not read: {text!r}")
    return dict(zip(METRIC_NAMES, (float(x) for x in found.groups())))


@dataclass
class LoopResult:
    """The closed loop: `data` (loop.csv as a DataFrame: t, theta_d, theta, e, u, ... in SI
    units), `metrics` (max_error, startup, steady_state, undershoot in deg; t_max_error,
    settling_time, window_end in s; max_u, u_max in V), `warnings`, `metrics_text`
    (metrics.txt), `csv` (loop.csv's bytes), `stdout`, and `out`, the folder kept (None:
    nothing kept)."""

    csv: bytes
    metrics: dict[str, float]
    warnings: list[str]
    metrics_text: str
    stdout: str
    out: Path | None = None

    @functools.cached_property
    def data(self) -> "pandas.DataFrame":
        """loop.csv as a DataFrame, parsed when first asked for: a sweep that reads the
        metrics alone does not pay for 20000 rows per run."""
        import pandas

        return pandas.read_csv(io.BytesIO(self.csv))

    def figure(self) -> "Figure":
        """The angle and its reference, the error and the command over time."""
        from matplotlib.figure import Figure

        d, deg = self.data, 180.0 / math.pi
        fig = Figure(figsize=(8, 6))
        axes = fig.subplots(3, 1, sharex=True)
        axes[0].plot(d["t"], d["theta_d"] * deg, "k", lw=0.8, label="theta_d")
        axes[0].plot(d["t"], d["theta"] * deg, "tab:red", lw=0.8, label="theta")
        axes[0].set(ylabel="[deg]")
        axes[0].legend(loc="upper right")
        axes[1].plot(d["t"], d["e"] * deg, "tab:red", lw=0.8)
        axes[1].set(ylabel="e [deg]")
        axes[2].plot(d["t"], d["u"], "tab:blue", lw=0.8)
        axes[2].set(xlabel="t [s]", ylabel="u [V]")
        for a in axes:
            a.grid(True)
        fig.suptitle(f"max error {self.metrics['max_error']:.4g} deg at "
                     f"{self.metrics['t_max_error']:.2f} s")
        fig.tight_layout()
        return fig


def loop(plant: PathLike | None = None, *, ssd: PathLike | None = None,
         input: str | None = None, position: str | None = None, velocity: str | None = None,
         amplifier: PathLike | None = None, coils: str | None = None,
         substeps: int | None = None, step: float | None = None,
         params: Mapping[str, Number] | None = None, model: int | None = None,
         controller_params: PathLike | Identified | None = None,
         reference_csv: PathLike | None = None, law: str | None = None,
         t_end: float | None = None, amplitude: float | None = None,
         offset: float | None = None, kp: float | None = None, duration: float | None = None,
         out: PathLike | None = None, plots: bool = False, echo: bool = False) -> LoopResult:
    """`closed-loop loop`: the closed loop on the plant through the mapping, with the demo's
    metrics. The plant and excitation options are identify's; controller_params: an .ssv or an
    `Identified` (else the command identifies first); reference_csv: t, theta_ref[, omega_ref,
    alpha_ref] (else Figure 6's reference from the plant's start); law: SMC, SMCSPO, TSMC or
    TSMCSPO (default); t_end in s (default 40). out: keep loop.csv and metrics.txt (and, with
    plots=True, the command's loop.png) there. echo: print what the command prints."""
    with _Output(out, "tsmcspo-loop-") as folder:
        ssv: PathLike | None
        if isinstance(controller_params, Identified):
            ssv = controller_params.write_ssv(folder.path / "controller.ssv")
        else:
            ssv = controller_params
        args = ["loop", *_plant_flags(plant, ssd, input, position, velocity, amplifier, coils,
                                      substeps, step, params, model),
                *_excitation_flags(amplitude, offset, kp, duration),
                "--fmu-dir", str(FMU_DIR), "--out", str(folder.path)]
        for flag, value in (("--controller-params", ssv), ("--reference-csv", reference_csv)):
            if value is not None:
                args.append(f"{flag}={os.fspath(value)}")
        if law is not None:
            args.append(f"--law={law}")
        if t_end is not None:
            args.append(f"--t-end={_number(t_end)}")
        if not plots:
            args.append("--no-plots")
        stdout = _commands.run("closed-loop", args, env=_commands.plant_environment(plant), echo=echo)
        csv = (folder.path / "loop.csv").read_bytes()
        text = (folder.path / "metrics.txt").read_text()
    warnings = [line[len("WARNING: "):] for line in text.splitlines()
                if line.startswith("WARNING: ")]
    return LoopResult(csv, parse_metrics(text), warnings, text, stdout, folder.given)


@dataclass
class StudyResult:
    """A study: `results` (results.csv: one row per run, its varied parameters, law, metrics
    in deg, s and V, status, message), `summary` (summary.txt: percentiles per law) and `out`,
    the folder kept (None: nothing kept)."""

    results: "pandas.DataFrame"
    summary: str
    out: Path | None = None
    varied: list[str] = field(default_factory=list)

    def figure(self, metric: str = "max_error") -> "Figure":
        """`metric` per law: against the first varied parameter, or its distribution when
        nothing is varied."""
        from matplotlib.figure import Figure

        fig = Figure(figsize=(7, 4))
        ax = fig.add_subplot()
        ok = self.results[self.results["status"] == "ok"]
        for law, rows in ok.groupby("law", sort=False):
            if self.varied:
                ax.plot(rows[self.varied[0]], rows[metric], "o", label=law, alpha=0.7)
            else:
                ax.hist(rows[metric], bins=20, alpha=0.6, label=law)
        ax.set(xlabel=self.varied[0] if self.varied else metric,
               ylabel=metric if self.varied else "runs", title=f"study: {metric}")
        ax.legend()
        ax.grid(True)
        fig.tight_layout()
        return fig


def study(spec: PathLike | Mapping[str, Any], *, workers: int | None = None,
          scheduler: str | None = None, chunk: int | None = None,
          out: PathLike | None = None, plots: bool = False,
          progress: bool = False) -> StudyResult:
    """`cargo xtask study`: a robustness study on Dask, through the same runner.

    spec: a study file (TOML) or its contents as a dict (relative FMU paths then from the
    current folder; the controller and plant default to the wheel's FMUs). workers: the
    LocalCluster's worker processes (default: the cores; 0: serially, no Dask); scheduler:
    tcp://HOST:PORT of a running Dask scheduler instead. chunk: runs per task. out: keep
    results.csv, runs.jsonl (a rerun resumes), summary.txt and, with plots=True, the pictures.
    A bad study raises TsmcspoError with the runner's message.
    """
    from .runner.execute import run_study
    from .runner.report import write_report
    from .runner.spec import Study, StudyError

    if workers is not None and workers < 0:
        raise ValueError(f"workers={workers}: must be >= 0")
    with _Output(out, "tsmcspo-study-") as folder, _commands.runner_environment():
        try:
            if isinstance(spec, Mapping):
                parsed = Study(os.path.join(os.getcwd(), "study.toml"), data=dict(spec))
            else:
                parsed = Study(os.fspath(spec))
            runs = parsed.runs()
            rows = run_study(parsed, str(folder.path), workers=workers, scheduler=scheduler,
                             chunk_size=chunk, progress=progress)
            summary = write_report(parsed, runs, rows, str(folder.path), plots=plots)
        except (StudyError, FileNotFoundError) as e:
            raise TsmcspoError(f"study: {e}") from e
        except (OSError, RuntimeError) as e:
            raise TsmcspoError(f"study: {e}; finished runs are in {folder.path}/runs.jsonl") from e
        import pandas

        results = pandas.read_csv(folder.path / "results.csv")
    return StudyResult(results, summary, folder.given, list(parsed.varied))
