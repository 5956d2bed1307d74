"""Robustness studies (studies/runner): the same rows serially, on a LocalCluster and on a real
`dask scheduler` with two `dask worker` processes; the same rows on workers in empty folders that
share no file with the client (what a run needs arrives through Dask, traced with strace); archive
entries outside their folder refused; no row lost when a worker dies; a failing FMU run is a row
with its message; the sampling is reproducible from the seed.

Every Dask process started here listens on 127.0.0.1 only, has a bounded lifetime and is killed
in a `finally`.
"""
import io
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import tomllib
import zipfile

import numpy as np
import psutil
import pytest

from loop_helpers import ROOT, fmu_path

sys.path.insert(0, os.path.join(ROOT, "studies"))
from runner import Study, StudyError, run_study  # noqa: E402
from runner import execute, tasks  # noqa: E402
from runner.report import summary  # noqa: E402

SMOKE = os.path.join(ROOT, "studies", "smoke.toml")
DASK = os.path.join(os.path.dirname(sys.executable), "dask")


@pytest.fixture(scope="session", autouse=True)
def batch_binary():
    """The FMUs packed and the batch command built (release), once per session."""
    fmu_path("tsmcspo.fmu")
    subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "closed-loop",
                    "--bin", "closed-loop-batch"], cwd=ROOT, check=True)


def smoke_data(**scenario):
    with open(SMOKE, "rb") as f:
        data = tomllib.load(f)
    data["scenario"].update(scenario)
    return data


def results(out):
    with open(os.path.join(out, "results.csv")) as f:
        return f.read()


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The smoke study run serially (no Dask): the reference every other way must give."""
    out = str(tmp_path_factory.mktemp("serial"))
    rows = run_study(Study(SMOKE), out, workers=0, progress=False)
    return out, rows


def test_smoke_study_rows(serial):
    out, rows = serial
    study = Study(SMOKE)
    assert len(rows) == 16 <= 20
    assert [r["run"] for r in rows] == list(range(16))
    header = results(out).splitlines()[0].split(",")
    assert header[:3] == ["run", "id", "law"]
    for name in study.varied + ["max_error", "steady_state", "max_u", "settling_time", "status"]:
        assert name in header
    for r in rows:
        assert r["status"] == "ok", r
        assert 0 < r["max_error"] < 0.1 and 0 < r["max_u"] < 10
    # TSMCSPO tracks better than SMCSPO on every plant of the smoke study (paired runs).
    by_law = {law: [r["max_error"] for r in rows if r["law"] == law] for law in study.laws}
    assert all(t < s for t, s in zip(by_law["TSMCSPO"], by_law["SMCSPO"]))
    assert "TSMCSPO: 8 runs (ok 8)" in summary(study, rows)


def test_resume_recomputes_nothing(serial, tmp_path):
    out, _ = serial
    journal = os.path.join(out, "runs.jsonl")
    before = open(journal).read()
    run_study(Study(SMOKE), out, workers=0, progress=False)
    assert open(journal).read() == before
    # An interrupted study: half of the journal kept, the rest recomputed, the same file.
    lines = before.splitlines(keepends=True)
    part = tmp_path / "part"
    part.mkdir()
    (part / "runs.jsonl").write_text("".join(lines[:7]) + lines[7][:20])  # torn last line
    calls = []
    run_study(Study(SMOKE), str(part), workers=0, chunk_size=1, progress=False,
              on_chunk=lambda n, total: calls.append(n))
    assert len(calls) == 16 - 7
    assert results(str(part)) == results(out)


@pytest.mark.parametrize("workers", [1, 2])
def test_local_cluster_gives_identical_rows(serial, tmp_path, workers):
    run_study(Study(SMOKE), str(tmp_path), workers=workers, chunk_size=3, progress=False)
    assert results(str(tmp_path)) == results(serial[0])


def isolated_env(home):
    """The environment of a process that knows nothing of the project: no PYTHONPATH, no cargo or
    project variables, its home and temporary directory in its own empty folder."""
    # LD_LIBRARY_PATH too: under `cargo xtask test` cargo puts the project's target folders
    # there, which a worker on another host does not have (its loader would search them).
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "LD_LIBRARY_PATH")
           and not k.startswith(("CARGO", "TSMCSPO_", "RUST"))}
    (home / "tmp").mkdir(parents=True)
    env.update(HOME=str(home), TMPDIR=str(home / "tmp"))
    return env


class DaskCluster:
    """A `dask scheduler` and `dask worker` processes on 127.0.0.1, bounded in time.

    isolated: every process starts in its own empty folder with `isolated_env`, and each worker
    runs under `strace -f`, which logs every file system call of it and its children (the batch
    command) to `traces[i]`.
    """

    def __init__(self, tmp, n_workers, isolated=False):
        self.procs, self.workers, self.homes, self.traces = [], [], [], []
        file = str(tmp / "scheduler.json")

        def start(command, name):
            home = tmp / name
            if not isolated:
                return subprocess.Popen(command, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.DEVNULL)
            self.homes.append(home)
            return subprocess.Popen(command, cwd=home, env=isolated_env(home),
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

        self.procs.append(start(
            [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", file, "--idle-timeout", "300"], "scheduler"))
        deadline = time.monotonic() + 60
        while not os.path.exists(file) or not open(file).read().strip():
            if time.monotonic() > deadline or self.procs[0].poll() is not None:
                self.close()
                raise RuntimeError("dask scheduler did not start within 60 s")
            time.sleep(0.1)
        time.sleep(0.2)
        self.address = json.load(open(file))["address"]
        for i in range(n_workers):
            command = [DASK, "worker", self.address, "--host", "127.0.0.1", "--nthreads", "1",
                       "--nworkers", "1", "--no-nanny", "--no-dashboard", "--death-timeout", "60",
                       "--lifetime", "300"]
            if isolated:
                trace = tmp / f"worker{i}.strace"
                self.traces.append(trace)
                command = ["strace", "-f", "--seccomp-bpf", "-qq", "-s", "4096",
                           "-e", "trace=%file,%process", "-o", str(trace), "--"] + command
            w = start(command, f"worker{i}")
            self.procs.append(w)
            self.workers.append(w)
        from distributed import Client
        with Client(self.address, timeout="30s") as c:
            c.wait_for_workers(n_workers, timeout=60)

    def close(self):
        for p in reversed(self.procs):
            if p.poll() is None and p.args[0] == "strace":
                # The traced worker first: strace then ends on its own with its log complete.
                try:
                    for child in psutil.Process(p.pid).children(recursive=True):
                        child.kill()
                    p.wait(timeout=30)
                except (psutil.NoSuchProcess, subprocess.TimeoutExpired):
                    pass
            if p.poll() is None:
                p.kill()
            p.wait(timeout=30)


@pytest.fixture
def cluster(tmp_path):
    c = DaskCluster(tmp_path, 2)
    try:
        yield c
    finally:
        c.close()


def test_existing_scheduler_with_two_workers_gives_identical_rows(serial, cluster, tmp_path):
    out = str(tmp_path / "out")
    run_study(Study(SMOKE), out, scheduler=cluster.address, chunk_size=2, progress=False)
    assert results(out) == results(serial[0])


def test_a_worker_killed_mid_study_loses_no_row(cluster, tmp_path):
    from distributed import Client
    # Longer runs (20 s) in chunks of 2, so that chunks are in flight when the worker dies.
    study = Study(SMOKE, smoke_data(t_end=20.0))
    reference = str(tmp_path / "serial")
    run_study(study, reference, workers=0, progress=False)
    killed = []

    def kill_one_worker(n_done, total):
        if not killed:
            victim = cluster.workers[0]
            victim.send_signal(signal.SIGKILL)
            victim.wait(timeout=30)
            killed.append(n_done)

    out = str(tmp_path / "out")
    rows = run_study(study, out, scheduler=cluster.address, chunk_size=2, progress=False,
                     on_chunk=kill_one_worker)
    assert killed and killed[0] < len(rows), "the worker must die before the study ends"
    assert len(rows) == 16
    assert results(out) == results(reference)
    with Client(cluster.address, timeout="30s") as c:
        assert len(c.scheduler_info()["workers"]) == 1


def traced_paths(trace):
    """Every absolute path in a strace log, with the system call that named it."""
    calls = re.compile(r'^\d+\s+(\w+)\((.*)$')
    for line in open(trace):
        m = calls.match(line)
        if m:
            for path in re.findall(r'"(/[^"]*)"', m.group(2)):
                yield m.group(1), path


def test_workers_that_share_no_file_run_from_what_dask_ships(serial, tmp_path, monkeypatch):
    """The client's batch binary and FMUs are copies in a folder of their own, deleted as soon as
    the study has packed them; the workers start in empty folders, know nothing of the project,
    and run under strace: the rows are those of the serial study, every worker unpacked the files
    into its cache and ran the batch binary and the FMUs from there, and no worker (nor a child
    of one) touched the project's tree or the client's folder."""
    client_files = tmp_path / "client"
    client_files.mkdir()
    for name in ("tsmcspo.fmu", "hydraulic_servo.fmu"):
        shutil.copy(fmu_path(name), client_files / name)
    shutil.copy(execute.batch_exe(), client_files / "closed-loop-batch")
    monkeypatch.setenv("TSMCSPO_BATCH", str(client_files / "closed-loop-batch"))
    data = smoke_data()
    data["controller"]["fmu"] = "tsmcspo.fmu"
    data["plant"]["fmu"] = "hydraulic_servo.fmu"
    study = Study(str(client_files / "smoke.toml"), data)
    connect = execute._client

    def connect_after_deleting_the_files(*args):
        shutil.rmtree(client_files)  # packed in memory by now: the workers cannot read them
        return connect(*args)

    monkeypatch.setattr(execute, "_client", connect_after_deleting_the_files)
    cluster = DaskCluster(tmp_path, 2, isolated=True)
    try:
        out = str(tmp_path / "out")
        run_study(study, out, scheduler=cluster.address, chunk_size=2, progress=False)
    finally:
        cluster.close()
    assert not client_files.exists()
    assert results(out) == results(serial[0])

    venv = [sys.prefix, os.path.realpath(sys.prefix)]
    # Resolving the venv's path visits the folders on the way there, and nothing in them.
    on_the_way = {os.path.dirname(v) for v in venv}
    for v in list(on_the_way):
        while v != os.path.dirname(v):
            v = os.path.dirname(v)
            on_the_way.add(v)
    forbidden = {ROOT, os.path.realpath(ROOT), str(client_files)}
    used = []
    for home, trace in zip(cluster.homes[1:], cluster.traces):
        caches = list((home / "tmp" / tasks.CACHE_NAME).iterdir())
        assert len(caches) == 1 and len(caches[0].name) == 64, caches
        cache = str(caches[0])
        assert os.access(os.path.join(cache, "bin", "closed-loop-batch"), os.X_OK)
        paths = list(traced_paths(trace))
        assert any(p.startswith(str(home)) for _, p in paths), f"{trace} logged nothing"
        for call, path in paths:
            if path in on_the_way or any(path == v or path.startswith(v + os.sep) for v in venv):
                continue  # the Python environment the worker runs in
            assert not any(path == f or path.startswith(f + os.sep) for f in forbidden), \
                f"a worker touched {path} ({call})"
        used += [p for call, p in paths if call == "execve" and p.endswith("closed-loop-batch")]
        assert all(p == os.path.join(cache, "bin", "closed-loop-batch")
                   for call, p in paths if call == "execve" and p.endswith("closed-loop-batch"))
        fmus_opened = [p for call, p in paths if p.endswith(".fmu") and call.startswith("open")]
        assert all(p.startswith(str(home / "tmp" / tasks.CACHE_NAME) + os.sep) for p in fmus_opened)
        used += [p for p in fmus_opened if p.startswith(cache + os.sep)]
    assert any(p.endswith("closed-loop-batch") for p in used), "no worker ran the batch"
    assert any(p.endswith("/plant/hydraulic_servo.fmu") for p in used), "no FMU opened"


def archive_with(name, data=b"x", mode=0o100644):
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as z:
        z.writestr("bin/fine.txt", b"fine")
        info = zipfile.ZipInfo(name)
        info.external_attr = mode << 16
        z.writestr(info, data)
    return buffer.getvalue()


@pytest.mark.parametrize("name", ["../escaped.txt", "plant/../../escaped.txt", "/ABS/escaped.txt",
                                  "..\\escaped.txt", "C:/escaped.txt"])
def test_an_archive_entry_outside_its_folder_is_refused(tmp_path, name):
    name = name.replace("/ABS", str(tmp_path))
    cache = tmp_path / "cache"
    with pytest.raises(tasks.UnsafeArchive) as e:
        tasks.unpack_cached(archive_with(name), cache=str(cache))
    assert repr(name) in str(e.value) and "outside its folder" in str(e.value)
    assert not cache.exists()
    assert [p.name for p in tmp_path.rglob("*")] == []


def test_an_archive_entry_that_is_a_symbolic_link_is_refused(tmp_path):
    cache = tmp_path / "cache"
    with pytest.raises(tasks.UnsafeArchive, match="'plant/link' is a symbolic link"):
        tasks.unpack_cached(archive_with("plant/link", b"../../etc", 0o120777), cache=str(cache))
    assert not cache.exists()


def test_shipped_files_are_unpacked_once_per_content_hash(tmp_path):
    fmus = {"controller": fmu_path("tsmcspo.fmu"), "plant": fmu_path("hydraulic_servo.fmu")}
    archive, key, files = execute.study_archive(execute.batch_exe(), fmus)
    assert execute.study_archive(execute.batch_exe(), fmus) == (archive, key, files)
    assert files == {"batch": "bin/closed-loop-batch", "controller": "controller/tsmcspo.fmu",
                     "plant": "plant/hydraulic_servo.fmu"}
    cache = tmp_path / "cache"
    root = tasks.unpack_cached(archive, key, cache=str(cache))
    assert root == str(cache / key)
    for role, path in fmus.items():
        assert open(os.path.join(root, files[role]), "rb").read() == open(path, "rb").read()
    assert os.access(os.path.join(root, files["batch"]), os.X_OK)
    assert not os.access(os.path.join(root, files["plant"]), os.X_OK)
    stamp = os.stat(os.path.join(root, files["plant"])).st_mtime_ns
    assert tasks.unpack_cached(archive, key, cache=str(cache)) == root  # cached: not rewritten
    assert os.stat(os.path.join(root, files["plant"])).st_mtime_ns == stamp
    other = archive_with("plant/other.fmu")
    assert tasks.unpack_cached(other, cache=str(cache)) != root
    assert sorted(p.name for p in cache.iterdir()) == sorted([key, tasks.content_key(
        tasks.read_entries(other))])
    with pytest.raises(ValueError, match=f"where {key} was sent"):
        tasks.unpack_cached(other, key, cache=str(cache))


def test_a_failing_fmu_run_is_a_row_with_its_message(tmp_path):
    data = smoke_data()
    data["vary"] = {"grid": {"plant.beta_e": {"values": [-1.0, 1e9]}}}
    study = Study(SMOKE, data)
    rows = run_study(study, str(tmp_path), workers=0, progress=False)
    assert len(rows) == 4
    failed = [r for r in rows if r["plant.beta_e"] == -1.0]
    assert len(failed) == 2
    for r in failed:
        assert r["status"] == "fmu_error"
        assert "beta_e = -1" in r["message"], r["message"]
        assert r["max_error"] is None
    assert all(r["status"] == "ok" for r in rows if r["plant.beta_e"] == 1e9)
    csv_rows = results(str(tmp_path)).splitlines()
    assert len(csv_rows) == 5 and "fmu_error" in csv_rows[1]


def test_an_enumeration_given_a_fraction_or_an_unknown_name_is_a_row_with_its_message(tmp_path):
    data = smoke_data()
    data["vary"] = {"grid": {"plant.model": {"values": [2.5]}}}
    data["plant"]["parameters"] = {"encoder_resolutoin": 0.0}
    data["study"]["laws"] = ["TSMCSPO"]
    rows = run_study(Study(SMOKE, data), str(tmp_path), workers=0, progress=False)
    assert [r["status"] for r in rows] == ["fmu_error"]
    assert "has no variable named `encoder_resolutoin`" in rows[0]["message"]
    data["plant"]["parameters"] = {}
    rows = run_study(Study(SMOKE, data), str(tmp_path / "b"), workers=0, progress=False)
    assert "`model` is an Integer or Enumeration; 2.5 is not a whole number" in rows[0]["message"]


def test_saturated_and_unstable_runs_are_classified(tmp_path):
    data = smoke_data(unstable_deg=1.0)
    data["study"]["laws"] = ["SMCSPO"]
    data["vary"] = {"grid": {"controller.u_max": {"values": [0.2, 10.0]}}}
    rows = run_study(Study(SMOKE, data), str(tmp_path), workers=0, progress=False)
    low, high = rows
    # The 4 s Figure 6 start needs ~0.34 V: at 0.2 V the command sits on its limit and the error
    # grows to ~2.8 deg, past unstable_deg = 1 (unstable wins over saturated); at 10 V it stays
    # at ~0.02 deg.
    assert low["status"] == "unstable" and "> unstable_deg = 1" in low["message"], low
    assert low["max_u"] == 0.2
    assert high["status"] == "ok" and high["max_u"] < 10.0
    data = smoke_data()
    data["study"]["laws"] = ["SMCSPO"]
    data["vary"] = {"grid": {"controller.u_max": {"values": [0.2]}}}
    (row,) = run_study(Study(SMOKE, data), str(tmp_path / "b"), workers=0, progress=False)
    assert row["status"] == "saturated" and row["message"] == "|u| reached u_max = 0.2 V", row


def test_sampling_is_reproducible_and_latin_hypercube_is_stratified():
    def sample(method, seed, n=50):
        data = smoke_data()
        data["vary"] = {"sample": {"method": method, "n": n, "seed": seed, "parameters": {
            "plant.Ps": {"relative": 0.3}, "plant.b": {"uniform": [1000.0, 3000.0]}}}}
        return [r["varied"] for r in Study(SMOKE, data).runs()]

    assert sample("monte_carlo", 1) == sample("monte_carlo", 1)
    assert sample("monte_carlo", 1) != sample("monte_carlo", 2)
    lhs = sample("latin_hypercube", 3)[:50]  # the first law's 50 samples
    ps = np.array([r["plant.Ps"] for r in lhs])
    b = np.array([r["plant.b"] for r in lhs])
    # One sample in each of the 50 strata of each range: Ps nominal 20 MPa +-30 %.
    assert sorted(np.floor((ps - 14e6) / 12e6 * 50).astype(int)) == list(range(50))
    assert sorted(np.floor((b - 1000.0) / 2000.0 * 50).astype(int)) == list(range(50))


@pytest.mark.parametrize("change, message", [
    (lambda d: d["study"].update(laws=["PID"]), "unknown law 'PID'"),
    (lambda d: d["scenario"].update(t_ende=4.0), "unknown key(s) ['t_ende']"),
    (lambda d: d["vary"]["grid"].update({"plant.m_load": {"from": 1.0, "n": 3}}),
     "needs values = [...] or from, to, n"),
    (lambda d: d["vary"]["sample"].pop("seed"), "vary.sample.seed = None"),
    (lambda d: d.update(derived={"plant.J_link": "__import__('os')"}), "only numbers"),
    (lambda d: d["plant"].update(parameters={"model": float("nan")}), "must be a finite number"),
    (lambda d: d["scenario"].update(window=[4.0, 1.0]), "from < to"),
    (lambda d: d["vary"]["grid"].update({"controller.controller": [1, 2]}), "use study.laws"),
])
def test_bad_study_files_are_refused_naming_the_key(change, message):
    data = smoke_data()
    change(data)
    with pytest.raises(StudyError) as e:
        Study(SMOKE, data).runs()
    assert message in str(e.value)


def test_the_command_interrupted_with_ctrl_c_resumes_where_it_stopped(tmp_path):
    # 192 runs of 40 s, ~6 s serially: Ctrl-C lands mid-study even if this process waits a
    # few seconds for a core (32 runs of ~1 s in all once finished before the signal).
    betas = ", ".join(f"{3e8 + k * 5e7:.6g}" for k in range(24))
    text = open(SMOKE).read()
    for old, new in [("t_end = 4.0", "t_end = 40.0"), ("window = [1.0, 4.0]", "window = [1.0, 25.0]"),
                     ("values = [3e8, 1.5e9]", f"values = [{betas}]")]:
        assert old in text
        text = text.replace(old, new)
    study_file = tmp_path / "longer.toml"
    study_file.write_text(text)
    out = tmp_path / "out"
    journal = out / "runs.jsonl"
    command = [sys.executable, "-m", "runner", str(study_file), "--out", str(out), "--workers", "0",
               "--chunk", "1", "--no-plots"]
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "studies"))
    p = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    try:
        deadline = time.monotonic() + 120
        while not (journal.exists() and journal.read_text().count("\n") >= 1):
            assert p.poll() is None and time.monotonic() < deadline, "no run finished"
            time.sleep(0.005)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait(timeout=30)
    assert p.returncode == 130, err
    assert "the same command resumes" in err
    total = len(Study(str(study_file)).runs())
    assert total == 192
    finished = journal.read_text().count("\n")
    assert 1 <= finished < total
    assert not (out / "results.csv").exists()
    # The same command again: only the missing runs, and the rows of an uninterrupted study.
    resumed = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{total - finished} runs serially" in resumed.stderr
    reference = tmp_path / "reference"
    run_study(Study(str(study_file)), str(reference), workers=0, progress=False)
    assert results(str(out)) == results(str(reference))
