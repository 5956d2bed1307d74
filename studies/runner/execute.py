"""Running a study: serially, on an embedded Dask LocalCluster, or on an existing scheduler.

Chunks of runs are Dask tasks; their results stream back as they finish and are appended at once
to `OUT/runs.jsonl` (one line per run, keyed by the run's hash), so an interrupted study resumes
where it stopped. `OUT/results.csv` is written from that file in study order, with every number
in its shortest round-trip form: the same study gives the same file byte for byte whichever way
it ran.
"""
import csv
import io
import json
import math
import os
import sys
import time
import zipfile

from . import tasks
from . import spec
from .spec import ROOT

METRICS = ["max_error", "t_max_error", "steady_state", "max_u", "settling_time"]
# Units of the metric columns (README "Robustness studies").
UNITS = {"max_error": "deg", "t_max_error": "s", "steady_state": "deg", "max_u": "V",
         "settling_time": "s"}


def batch_exe():
    """The native batch command, as `cargo build --release -p closed-loop` leaves it."""
    given = os.environ.get("TSMCSPO_BATCH")
    if given:
        return given
    target = os.environ.get("CARGO_TARGET_DIR") or os.path.join(ROOT, "target")
    return os.path.join(target, "release", "closed-loop-batch")


def load_done(path):
    """Results already on disk, by run id (a torn last line from an interrupt is ignored)."""
    done = {}
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                try:
                    r = json.loads(line)
                except json.JSONDecodeError:
                    continue
                done[r["id"]] = r
    return done


class Progress:
    """A progress bar on stderr: redrawn in place on a terminal, a line per 10 % otherwise."""

    def __init__(self, total, already, enabled=True):
        self.total, self.count, self.enabled = total, already, enabled
        self.start, self.fresh = time.monotonic(), 0
        self.tty = sys.stderr.isatty()
        self.last_decile = -1

    def advance(self, n):
        self.count += n
        self.fresh += n
        if not self.enabled:
            return
        frac = self.count / self.total if self.total else 1.0
        dt = time.monotonic() - self.start
        rate = self.fresh / dt if dt > 0 else 0.0
        left = self.total - self.count
        eta = f"{left / rate:.0f} s" if rate > 0 else "?"
        bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
        text = f"[{bar}] {self.count}/{self.total} runs, {rate:.1f} runs/s, eta {eta}"
        if self.tty:
            print("\r" + text, end="" if left else "\n", file=sys.stderr, flush=True)
        elif int(10 * frac) > self.last_decile:
            self.last_decile = int(10 * frac)
            print(text, file=sys.stderr, flush=True)


def _chunks(items, size):
    return [items[i:i + size] for i in range(0, len(items), size)]


def _fmt(x):
    if x is None:
        return ""
    if isinstance(x, float):
        return repr(x) if math.isfinite(x) else ""
    return str(x)


def write_results(study, runs, done, path):
    """results.csv: one row per run in study order; the varied parameters, law, metrics, status."""
    columns = ["run", "id", "law"] + study.varied + list(study.derived) + METRICS + ["status", "message"]
    rows = []
    for run in runs:
        r = done[run["batch"]["id"]]
        row = {"run": run["index"], "id": run["batch"]["id"], "law": run["law"], **run["varied"],
               **{m: r.get(m) for m in METRICS}, "status": r["status"],
               "message": r.get("message", "")}
        rows.append(row)
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        for row in rows:
            w.writerow([_fmt(row.get(c)) for c in columns])
    os.replace(tmp, path)
    return rows


def _shipped_by_value(module):
    """The module's namespace, compiled afresh under a name no process can import, so that Dask
    pickles its functions by value (cloudpickle): the scheduler and the workers need neither this
    package nor anything but the standard library to run them. The code objects name no file of
    the client's, so no worker ever looks for one (a traceback's source lines)."""
    namespace = {"__name__": "study_task_by_value"}
    with open(module.__file__) as f:
        exec(compile(f.read(), f"<{module.__name__}, shipped by value>", "exec"), namespace)
    return namespace


def study_archive(exe, fmus):
    """The files a worker needs, as one zip archive (bytes), their content hash and where each
    role lies inside: the batch binary (executable), the controller FMU and the plant (an FMU or
    an .ssp under its own name, a system folder with all its files). Built in memory with fixed time stamps, so equal files give equal bytes."""
    roles = {"batch": "bin/" + os.path.basename(exe)}
    packed = [(roles["batch"], exe, True)]
    for role, path in sorted(fmus.items()):
        if spec.is_system(path) and not path.lower().endswith(".ssp"):
            # A system folder (or an .ssd's folder) travels whole, under the folder's name.
            folder = spec.system_folder(path)
            base = f"{role}/{os.path.basename(os.path.abspath(folder))}"
            packed += [(f"{base}/{name}", full, False) for name, full in spec.folder_files(folder)]
            roles[role] = base if os.path.isdir(path) else f"{base}/{os.path.basename(path)}"
        else:
            roles[role] = f"{role}/{os.path.basename(path)}"
            packed.append((roles[role], path, False))
    entries = []
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as z:
        for name, path, executable in sorted(packed):
            with open(path, "rb") as f:
                data = f.read()
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = (0o100755 if executable else 0o100644) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, data)
            entries.append((name, executable, data))
    key = tasks.content_key(entries)
    return buffer.getvalue(), key, roles


def _client(workers, scheduler):
    from distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler, timeout="30s"), None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None, silence_logs=40)
    return Client(cluster), cluster


def run_study(study, out, workers=None, scheduler=None, chunk_size=None, progress=True,
              on_chunk=None, stats=None):
    """Runs what is not done yet of `study` into the directory `out`; returns the rows.

    workers: 0 runs serially in this process (no Dask); N an embedded LocalCluster of N
    single-threaded worker processes (default: this machine's cores). scheduler: the address
    (tcp://HOST:PORT) of an existing Dask scheduler, used instead of a LocalCluster.
    on_chunk(n_done, n_total): called after each chunk is on disk (tests use it to interrupt).
    stats: a dict that receives runs, seconds (from the first worker up to the last result) and
    workers (the benchmarks read it).
    """
    os.makedirs(out, exist_ok=True)
    exe = batch_exe()
    if not os.path.exists(exe):
        raise FileNotFoundError(f"{exe} is missing: build it with "
                                "`cargo build --release -p closed-loop` (cargo xtask study does)")
    runs = study.runs()
    journal = os.path.join(out, "runs.jsonl")
    done = load_done(journal)
    todo, seen = [], set()
    for run in runs:
        rid = run["batch"]["id"]
        if rid not in done and rid not in seen:
            seen.add(rid)
            todo.append(run["batch"])
    n_workers = workers if workers is not None else (os.cpu_count() or 1)
    if chunk_size is None:
        chunk_size = max(1, min(50, math.ceil(len(todo) / (8 * max(n_workers, 1)))))
    chunks = _chunks(todo, chunk_size)
    bar = Progress(len(runs), len(runs) - len(todo), progress)
    args = (exe, study.fmus["controller"], study.fmus["plant"])
    start = time.monotonic()
    with open(journal, "a") as log:
        def record(results):
            for r in results:
                r.pop("seconds", None)  # wall time: for benchmarks, not a result
                log.write(json.dumps(r, allow_nan=False) + "\n")
                done[r["id"]] = r
            log.flush()
            os.fsync(log.fileno())
            bar.advance(len(results))
            if on_chunk:
                on_chunk(len(done), len(runs))

        if not chunks:
            mode = "(nothing to do)"
        elif n_workers == 0 and not scheduler:
            for c in chunks:
                record(tasks.run_chunk(*args, c, study.mapping, study.fmus.get("amplifier")))
            mode = "serially"
        else:
            from distributed import as_completed
            shipped = _shipped_by_value(tasks)
            # The workers share no file with this process: the batch binary and the FMUs travel
            # through Dask, once per worker, in a plugin that workers joining later receive too.
            archive, key, files = study_archive(exe, study.fmus)
            plugin_name = f"tsmcspo-study-files-{key[:20]}"
            client, cluster = _client(n_workers, scheduler)
            try:
                client.register_plugin(shipped["study_files_plugin"](key, archive, files),
                                       name=plugin_name)
                # The clock starts when a worker is there: runs/s measures runs, not start-up.
                client.wait_for_workers(1, timeout=60)
                start = bar.start = time.monotonic()
                futures = [client.submit(shipped["run_shipped_chunk"], plugin_name, c,
                                         study.mapping, pure=False, retries=1)
                           for c in chunks]
                for future in as_completed(futures):
                    record(future.result())
                    future.release()
                n_workers = len(client.scheduler_info()["workers"])
            finally:
                try:
                    client.unregister_worker_plugin(plugin_name)
                except Exception:  # a plugin never registered, a scheduler gone: nothing to drop
                    pass
                client.close()
                if cluster is not None:
                    cluster.close()
            mode = f"on {scheduler}" if scheduler else "on a LocalCluster"
            mode += f" of {n_workers} worker(s)"
    elapsed = time.monotonic() - start
    if stats is not None:
        stats.update(runs=len(todo), seconds=elapsed, workers=n_workers)
    if todo and progress:
        print(f"{len(todo)} runs {mode} in {elapsed:.2f} s: {len(todo) / elapsed:.1f} runs/s",
              file=sys.stderr)
    rows = write_results(study, runs, done, os.path.join(out, "results.csv"))
    return rows
