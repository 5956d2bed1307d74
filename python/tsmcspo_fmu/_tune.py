"""`tune`: the closed-loop tuner of the study runner (runner/tune.py, docs/tune.md) from Python."""
from __future__ import annotations

import contextlib
import io
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

from . import _commands
from ._api import Number, PathLike, _Output, _read_ssv, write_ssv
from ._commands import TsmcspoError

if TYPE_CHECKING:
    import pandas
    from matplotlib.figure import Figure


@dataclass
class TuneResult:
    """A tune: `trials` (trials.csv: one row per trial, its point, status, objective and
    constraint figures), `parameters` (the tuned controller.ssv's), `ssv` (its bytes), `report`
    (report.txt) and `out`, the folder kept (None: nothing kept)."""

    trials: "pandas.DataFrame"
    parameters: dict[str, Number]
    ssv: bytes
    report: str
    out: Path | None = None

    def write_ssv(self, path: PathLike) -> Path:
        """Writes the tuned controller.ssv (the tuner's bytes) to `path` (a file, or a folder
        to hold controller.ssv); returns the file's path."""
        return write_ssv(self.ssv, path)

    def figure(self) -> "Figure":
        """The objective of every trial that ran, and the best so far."""
        from matplotlib.figure import Figure

        fig = Figure(figsize=(7, 4))
        ax = fig.add_subplot()
        ok = self.trials[self.trials["status"] == "ok"]
        ax.plot(ok["trial"], ok["objective"], "o", alpha=0.6, label="trial")
        ax.plot(ok["trial"], ok["objective"].cummin(), "k-", label="best so far")
        ax.set(xlabel="trial", ylabel="objective", title="tune")
        ax.set_yscale("log")
        ax.legend()
        ax.grid(True)
        fig.tight_layout()
        return fig


def _tuner() -> Any:
    try:
        from .runner import tune_cli
    except ImportError as e:
        raise TsmcspoError(f"this wheel carries no tuner (runner/tune_cli.py): {e}") from e
    return tune_cli


def tune(spec: PathLike | Mapping[str, Any] | None = None, *, plant: PathLike | None = None,
         out: PathLike | None = None, workers: int | None = None, scheduler: str | None = None,
         plots: bool = False, params: Mapping[str, Number] | None = None,
         **options: Any) -> TuneResult:
    """`cargo xtask tune`: the controller's parameters tuned in closed loop on the plant.

    spec: a study file (TOML) or dict with a [tune] section; or plant= with the command line's
    options by their names (input, position, velocity, amplifier, coils, substeps, step, model,
    offset, amplitude, controller_params, reference_csv, law, t_end, unstable_deg, tune (e.g.
    "J1,D1"), range (["NAME=LO:HI", ...]), budget, batch, seed, patience, objective, robust,
    max_saturated, max_sign_changes, max_variation) and params={"NAME": value}; without
    controller_params identify runs first. workers, scheduler: as for `study`. out: keep
    trials.csv, controller.ssv, report.txt, runs.jsonl (a rerun resumes) there.
    A refusal raises TsmcspoError with the tuner's message.
    """
    if (spec is None) == (plant is None):
        raise ValueError("give a study (spec) with [tune], or plant= with its mapping (not both)")
    tune_cli = _tuner()
    with _Output(out, "tsmcspo-tune-") as folder, _commands.runner_environment():
        if spec is not None:
            from .runner.spec import StudyError
            from .runner.tune import tune as run_tune

            try:
                data = dict(spec) if isinstance(spec, Mapping) else os.fspath(spec)
                run_tune(data, str(folder.path), workers=workers, scheduler=scheduler,
                         progress=False, report=True)
            except (StudyError, FileNotFoundError, OSError, RuntimeError) as e:
                raise TsmcspoError(f"tune: {e}") from e
        else:
            argv = ["--plant", os.fspath(plant), "--out", str(folder.path)]
            for name, value in options.items():
                flag = "--" + name.replace("_", "-")
                for v in value if isinstance(value, (list, tuple)) else [value]:
                    argv += [flag, os.fspath(v) if isinstance(v, os.PathLike) else str(v)]
            for name, value in (params or {}).items():
                argv += ["--param", f"{name}={value!r}"]
            if workers is not None:
                argv += ["--workers", str(workers)]
            if scheduler is not None:
                argv += ["--scheduler", scheduler]
            if not plots:
                argv.append("--no-plots")
            env = _commands.plant_environment(plant)
            given = os.environ.get("LD_PRELOAD")
            os.environ.update(env)
            messages = io.StringIO()
            try:
                with contextlib.redirect_stderr(messages):
                    code = tune_cli.main(argv)
            finally:
                if env and given is None:
                    os.environ.pop("LD_PRELOAD", None)
            if code != 0:
                lines = [line for line in messages.getvalue().splitlines()
                         if line.startswith("tune")]
                raise TsmcspoError("\n".join(lines) or f"tune failed ({code})", returncode=code)
        import pandas

        trials = pandas.read_csv(folder.path / "trials.csv")
        ssv = (folder.path / "controller.ssv").read_bytes()
        report_path = folder.path / "report.txt"
        report = report_path.read_text() if report_path.exists() else ""
    return TuneResult(trials, _read_ssv(ssv.decode()), ssv, report, folder.given)
