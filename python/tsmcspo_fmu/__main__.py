"""`python -m tsmcspo_fmu COMMAND ...`: the command line of `cargo xtask`, from the wheel.

    demo [--out DIR] [--no-plots]      Table 2, Section 5's analogue, Figure 2 (default out ./demo)
    identify ARGS                      closed-loop identify ARGS
    loop ARGS                          closed-loop loop ARGS (default --out ./plant-loop)
    run ARGS, bench ARGS               closed-loop run/bench ARGS
    study FILE.toml --out DIR [...]    a robustness study on Dask (the study runner)
    tune ...                           the closed-loop tuner (the study runner's)
    fmu-path NAME [--standard 3.0]     where the wheel's FMU NAME is

The master's commands run the wheel's `closed-loop` binary on the wheel's FMUs (--fmu-dir);
an FMU exported by pythonfmu gets this Python's libpython preloaded.
"""
from __future__ import annotations

import subprocess
import sys
from typing import Sequence

from . import _commands
from ._api import fmu_path

# Commands of closed-loop that read the controller (and the demo's plant) from --fmu-dir.
WITH_FMU_DIR = {"demo", "loop", "run", "bench"}
DEFAULT_OUT = {"demo": "demo", "loop": "plant-loop"}


def _value(args: Sequence[str], flag: str) -> str | None:
    for i, a in enumerate(args):
        if a == flag and i + 1 < len(args):
            return args[i + 1]
        if a.startswith(flag + "="):
            return a.split("=", 1)[1]
    return None


def master(command: str, args: Sequence[str]) -> int:
    """closed-loop COMMAND ARGS with the wheel's FMUs; its output as it prints it."""
    argv = [command, *args]
    given = set(a.split("=", 1)[0] for a in args)
    if command in WITH_FMU_DIR and "--fmu-dir" not in given:
        argv += ["--fmu-dir", str(_commands.FMU_DIR)]
    if command in DEFAULT_OUT and "--out" not in given and not {"-h", "--help"} & given:
        argv += ["--out", DEFAULT_OUT[command]]
    env = _commands.environment(_commands.plant_environment(_value(args, "--plant")))
    return subprocess.run([str(_commands.executable("closed-loop")), *argv], env=env).returncode


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] in ("-h", "--help", "help"):
        print(__doc__)
        return 0 if args else 2
    command, rest = args[0], args[1:]
    try:
        if command in ("demo", "identify", "loop", "run", "bench"):
            return master(command, rest)
        if command == "study":
            from .runner.__main__ import main as study_main

            with _commands.runner_environment():
                return study_main(rest)
        if command == "tune":
            from ._tune import _tuner

            tune_cli = _tuner()
            with _commands.runner_environment():
                return tune_cli.main(rest)
        if command == "fmu-path":
            if not rest or rest[0].startswith("-"):
                print("usage: python -m tsmcspo_fmu fmu-path NAME [--standard 2.0|3.0]",
                      file=sys.stderr)
                return 2
            print(fmu_path(rest[0], _value(rest, "--standard") or "2.0"))
            return 0
    except (ValueError, _commands.TsmcspoError) as e:
        print(f"tsmcspo_fmu: {e}", file=sys.stderr)
        return 2
    print(f"tsmcspo_fmu: unknown command {command!r}\n{__doc__}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
