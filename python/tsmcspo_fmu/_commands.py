"""Where the wheel put its files, and running the master's binaries as the command line does."""
from __future__ import annotations

import contextlib
import importlib.metadata
import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path
from typing import Iterator, Mapping, Sequence

PACKAGE = Path(__file__).resolve().parent
FMU_DIR = PACKAGE / "fmu"
PLOT_SCRIPT = PACKAGE / "plot.py"
DISTRIBUTION = "tsmcspo_fmu"


class TsmcspoError(RuntimeError):
    """A command of the master or of the study runner refused or failed; the message is the one
    the command line prints (its standard error), `stdout` what it printed before."""

    def __init__(self, message: str, *, command: Sequence[str] = (), stdout: str = "",
                 returncode: int | None = None) -> None:
        super().__init__(message)
        self.command = list(command)
        self.stdout = stdout
        self.returncode = returncode


def executable(name: str) -> Path:
    """The installed binary `name` (closed-loop, closed-loop-batch): one of the wheel's scripts,
    wherever pip put them (a venv's bin/, ~/.local/bin with --user, a --prefix)."""
    try:
        dist = importlib.metadata.distribution(DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        dist = None
    for f in (dist.files or []) if dist is not None else []:
        if f.name == name:
            path = Path(str(dist.locate_file(f))).resolve()
            if path.is_file():
                return path
    path = Path(sysconfig.get_path("scripts")) / name
    if path.is_file():
        return path
    raise TsmcspoError(f"{name} is not installed beside the tsmcspo_fmu package: reinstall the "
                       "wheel (pip install --force-reinstall tsmcspo_fmu-*.whl)")


def environment(extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """The binaries' environment: the plots through this Python and the wheel's plot script."""
    env = dict(os.environ)
    env.setdefault("TSMCSPO_PYTHON", sys.executable)
    env["TSMCSPO_PLOT_SCRIPT"] = str(PLOT_SCRIPT)
    env.update(extra or {})
    return env


def run(name: str, args: Sequence[str], *, env: Mapping[str, str] | None = None,
        echo: bool = False) -> str:
    """Runs binary `name` with `args`; returns its standard output. A failure raises
    TsmcspoError with the command's message. echo: print its output as it would be printed."""
    command = [str(executable(name)), *args]
    done = subprocess.run(command, capture_output=True, text=True, env=environment(env),
                          stdin=subprocess.DEVNULL)
    if echo:
        print(done.stdout, end="")
    if done.returncode != 0:
        message = done.stderr.strip() or f"{name} failed with exit code {done.returncode}"
        raise TsmcspoError(message, command=command, stdout=done.stdout,
                           returncode=done.returncode)
    return done.stdout


def libpython() -> Path | None:
    """This Python's shared libpython, which an FMU exported by pythonfmu needs in the process."""
    libdir, soname = sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("INSTSONAME")
    if not libdir or not soname:
        return None
    path = Path(libdir) / soname
    return path if path.is_file() else None


def embeds_python(path: str | os.PathLike[str]) -> bool:
    """Whether the FMU at `path` is one that pythonfmu exported (its binary embeds CPython)."""
    try:
        with zipfile.ZipFile(path) as z:
            head = z.read("modelDescription.xml")[:4000].decode("utf-8", "replace")
    except (OSError, KeyError, zipfile.BadZipFile):
        return False
    return 'generationTool="PythonFMU' in head or "generationTool='PythonFMU" in head


def plant_environment(plant: str | os.PathLike[str] | None) -> dict[str, str]:
    """LD_PRELOAD of this Python's libpython for a pythonfmu plant (the command line needs it set
    by hand, docs/loop.md); nothing when the user set LD_PRELOAD or the plant needs none."""
    if plant is None or "LD_PRELOAD" in os.environ or not embeds_python(plant):
        return {}
    library = libpython()
    return {"LD_PRELOAD": str(library)} if library else {}


# What study() and tune() import beyond the base install, by import name -> distribution: the
# `studies` extra (pyproject.toml), so that `pip install` for the demo, identify and loop stays
# small.
STUDIES_EXTRA = {"scipy": "scipy", "fmpy": "fmpy", "distributed": "dask[distributed]",
                 "cma": "cma"}


def require_studies_extra() -> None:
    """Raises TsmcspoError naming the extra when one of its packages is not installed."""
    import importlib.util

    missing = [dist for module, dist in STUDIES_EXTRA.items()
               if importlib.util.find_spec(module) is None]
    if missing:
        raise TsmcspoError(f"studies and tunes need {', '.join(missing)}: "
                           "pip install --find-links FOLDER_OF_THE_WHEEL 'tsmcspo_fmu[studies]'")


@contextlib.contextmanager
def runner_environment() -> Iterator[None]:
    """The study runner's TSMCSPO_FMU_DIR and TSMCSPO_BATCH, the wheel's, for the time of a call
    (the user's own settings win). The runner needs the `studies` extra."""
    require_studies_extra()
    given = {k: os.environ.get(k) for k in ("TSMCSPO_FMU_DIR", "TSMCSPO_BATCH")}
    os.environ.setdefault("TSMCSPO_FMU_DIR", str(FMU_DIR))
    os.environ.setdefault("TSMCSPO_BATCH", str(executable("closed-loop-batch")))
    try:
        yield
    finally:
        for key, value in given.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
