"""`closed-loop-batch --serve` and the runner's `tasks.BatchServer`, the process a Dask worker
keeps with its FMUs loaded: it answers chunk after chunk with the rows a one-shot chunk gives; a
hung chunk is killed and its runs become fmu_error rows; a server that cannot start says why; a
malformed line ends it with a message naming the line; no server outlives its study.
"""
import json
import os
import subprocess
import sys

import psutil
import pytest

from loop_helpers import ROOT, fmu_path

sys.path.insert(0, os.path.join(ROOT, "studies"))
from runner import Study, run_study  # noqa: E402
from runner import execute, tasks  # noqa: E402

SMOKE = os.path.join(ROOT, "studies", "smoke.toml")


@pytest.fixture(scope="module")
def smoke():
    """The smoke study's batch runs and FMUs, with the batch command built."""
    fmu_path("tsmcspo.fmu")
    subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "closed-loop",
                    "--bin", "closed-loop-batch"], cwd=ROOT, check=True)
    study = Study(SMOKE)
    return study, [r["batch"] for r in study.runs()]


def without_seconds(rows):
    return [{k: v for k, v in r.items() if k != "seconds"} for r in rows]


def test_a_server_answers_chunk_after_chunk_as_one_shot_chunks(smoke):
    study, runs = smoke
    assert len(runs) >= 3
    fmus = study.fmus
    one_shot = tasks.run_chunk(execute.batch_exe(), fmus["controller"], fmus["plant"], runs)
    server = tasks.BatchServer(execute.batch_exe(), fmus["controller"], fmus["plant"])
    try:
        served = server.run(runs[:1]) + server.run(runs[1:3]) + server.run(runs[3:])
        again = server.run(runs[:1])
    finally:
        server.close()
    assert without_seconds(served) == without_seconds(one_shot)
    assert without_seconds(again) == without_seconds(one_shot[:1])
    assert not server.alive and server.process.poll() == 0


def test_a_hung_chunk_is_killed_and_its_runs_are_fmu_error_rows(smoke, monkeypatch):
    study, runs = smoke
    # A 40 s loop with no time allowed for it stands in for an FMU that never returns.
    monkeypatch.setattr(tasks, "STARTUP_SECONDS", 0.0)
    monkeypatch.setattr(tasks, "SECONDS_PER_SIMULATED_SECOND", 1e-6)
    long_runs = [dict(r, t_end=40.0) for r in runs[:2]]
    server = tasks.BatchServer(execute.batch_exe(), study.fmus["controller"], study.fmus["plant"])
    rows = server.run(long_runs)
    assert [r["id"] for r in rows] == [r["id"] for r in long_runs]
    assert rows[-1]["status"] == "fmu_error" and "did not finish" in rows[-1]["message"]
    assert not server.alive and server.process.poll() is not None
    with pytest.raises(RuntimeError, match="stopped"):
        server.run(runs[:1])


def test_a_server_that_cannot_load_its_fmus_says_why(smoke, tmp_path):
    study, runs = smoke
    missing = str(tmp_path / "no_such.fmu")
    server = tasks.BatchServer(execute.batch_exe(), missing, study.fmus["plant"])
    with pytest.raises(RuntimeError, match="no_such.fmu"):
        server.run(runs[:1])
    assert not server.alive


@pytest.mark.parametrize("lines, message", [
    (['{"controller_fmu": "C", "plant_fmu": "P", "runs": []}'], "runs come on the lines after"),
    (["not json"], "first line is not a JSON chunk"),
    ([], "stdin ended before"),
])
def test_serve_refuses_a_bad_first_line_naming_it(lines, message):
    text = "".join(f"{line}\n" for line in lines)
    done = subprocess.run([execute.batch_exe(), "--serve"], input=text, capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 1 and message in done.stderr, done.stderr


def test_serve_ends_at_a_line_that_is_not_a_list_of_runs_naming_the_line(smoke):
    study, runs = smoke
    header = {"controller_fmu": study.fmus["controller"], "plant_fmu": study.fmus["plant"],
              "plant_mapping": None}
    for bad in ["{oops", json.dumps(runs[0])]:  # not JSON; one run, not a list of them
        text = "\n".join([json.dumps(header), json.dumps(runs[:1]), bad]) + "\n"
        done = subprocess.run([execute.batch_exe(), "--serve"], input=text, capture_output=True,
                              text=True, timeout=60)
        assert done.returncode == 1 and "line 3 is not a JSON list of runs" in done.stderr, bad
        assert [json.loads(line)["id"] for line in done.stdout.splitlines()] == [runs[0]["id"]]


def batch_processes():
    found = []
    for p in psutil.process_iter(["name", "cmdline"]):
        try:
            if "--serve" in (p.info["cmdline"] or []) and p.info["name"] == "closed-loop-batch":
                found.append(p.pid)
        except psutil.Error:
            pass
    return found


def test_no_server_outlives_its_study(smoke, tmp_path):
    study, _ = smoke
    before = set(batch_processes())
    rows = run_study(study, str(tmp_path), workers=2, progress=False)
    assert rows and all(r["status"] == "ok" for r in rows)
    assert set(batch_processes()) - before == set()
