"""tsmcspo_fmu: the TSMCSPO controller and the hydraulic servo plant as FMI 2.0/3.0 FMUs, with
their native master, for Python (docs/python.md).

    from tsmcspo_fmu import fmu_path, identify, loop, study
    fmpy.simulate_fmu(fmu_path("hydraulic_servo"))
    rec = identify(fmu_path("hydraulic_servo"), model=2)
    run = loop(fmu_path("hydraulic_servo"), model=2, controller_params=rec)
    run.data, run.metrics, run.figure()

The functions run the command line's binaries (`closed-loop`, `closed-loop-batch`, installed
with the wheel) and its study runner, so their results are the command line's.
"""
from ._api import (Identified, LoopResult, StudyResult, fmu_path, identify, loop,
                   parse_metrics, ssp_path, study)
from ._commands import TsmcspoError, executable
from ._tune import TuneResult, tune

__all__ = ["Identified", "LoopResult", "StudyResult", "TuneResult", "TsmcspoError",
           "executable", "fmu_path", "identify", "loop", "parse_metrics", "ssp_path", "study",
           "tune"]
