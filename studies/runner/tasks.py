"""What a worker runs: chunks of runs through the native batch command (a process per chunk, or
one kept per worker with its FMUs loaded), and the unpacking of the files a study ships to its
workers.

Standard library only, and shipped to the workers by value (cloudpickle), so a Dask worker needs
neither this package nor numpy, nor any file of the client's: on a cluster the batch binary and
the FMUs arrive through Dask as one archive (`study_files_plugin`), which each worker unpacks once
into a cache keyed by the archive's content hash.
"""
import hashlib
import io
import json
import os
import select
import shutil
import stat
import subprocess
import tempfile
import threading
import time
import zipfile

# A chunk that takes longer than this (per run, plus a start-up allowance) is a hung FMU: its runs
# become rows with status fmu_error instead of a study that never ends.
SECONDS_PER_SIMULATED_SECOND = 0.5
STARTUP_SECONDS = 30.0

# Where a worker unpacks shipped study files: $TSMCSPO_STUDY_CACHE, else this folder in its
# temporary directory. One subfolder per content hash, so workers of one host share it safely.
CACHE_ENV = "TSMCSPO_STUDY_CACHE"
CACHE_NAME = "tsmcspo-study-cache"


def _with_amplifier(plant_mapping, amplifier):
    """The batch command's mapping: `plant_mapping` and the amplifier card's FMU its coils take."""
    return plant_mapping if amplifier is None else {**plant_mapping, "amplifier": amplifier}


def _timeout(runs):
    """Seconds after which a chunk of `runs` counts as a hung FMU."""
    return STARTUP_SECONDS + sum(SECONDS_PER_SIMULATED_SECOND * r["t_end"] for r in runs)


def _hung(runs, results, timeout):
    """`results` and, for the runs after them, fmu_error rows: the chunk ran out of time."""
    message = f"the batch command did not finish within {timeout:.0f} s (hung FMU?)"
    return results + [{"id": r["id"], "status": "fmu_error", "message": message}
                      for r in runs[len(results):]]


def _same_runs(exe, results, runs):
    """RuntimeError unless `results` answer `runs`, in order."""
    if [r.get("id") for r in results] != [r["id"] for r in runs]:
        raise RuntimeError(f"{exe} returned {len(results)} results for {len(runs)} runs")


def run_chunk(batch_exe, controller_fmu, plant_fmu, runs, plant_mapping=None, amplifier=None):
    """Runs `runs` (batch inputs with an `id`) in one `closed-loop-batch` process; returns one
    result dict per run, in order. The plant is one FMU or an SSP system; `plant_mapping` names
    its connectors (None: the own plant's), `amplifier` the amplifier card's FMU its coils
    take. A chunk the batch command refuses raises RuntimeError."""
    chunk = {"controller_fmu": controller_fmu, "plant_fmu": plant_fmu,
             "plant_mapping": _with_amplifier(plant_mapping, amplifier), "runs": runs}
    timeout = _timeout(runs)
    try:
        done = subprocess.run([batch_exe], input=json.dumps(chunk, allow_nan=False),
                              capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired as e:
        lines = (e.stdout or b"").decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        results = []
        for line in lines.splitlines():
            try:
                results.append(json.loads(line))
            except json.JSONDecodeError:  # the line being written when the clock ran out
                break
        return _hung(runs, results, timeout)
    if done.returncode != 0:
        raise RuntimeError(f"{batch_exe} failed ({done.returncode}): {done.stderr.strip()}")
    results = [json.loads(line) for line in done.stdout.splitlines() if line.strip()]
    _same_runs(batch_exe, results, runs)
    return results


class BatchServer:
    """One `closed-loop-batch --serve` process with a chunk's FMUs loaded: `run(runs)` gives what
    `run_chunk` gives for the same runs, without a process start and the FMUs' unpacking per
    chunk. A hung chunk kills the process (its runs become fmu_error rows, as in `run_chunk`);
    a process that died raises RuntimeError. Either way `alive` turns False: make a new one."""

    def __init__(self, batch_exe, controller_fmu, plant_fmu, plant_mapping=None, amplifier=None):
        self.exe = batch_exe
        # stderr to a file, not a pipe: a process that logs much must never block on it.
        self.stderr = tempfile.TemporaryFile()
        self.process = subprocess.Popen([batch_exe, "--serve"], stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, stderr=self.stderr)
        self.buffer = b""
        self.alive = True
        self._send({"controller_fmu": controller_fmu, "plant_fmu": plant_fmu,
                    "plant_mapping": _with_amplifier(plant_mapping, amplifier)})

    def _send(self, value):
        try:
            self.process.stdin.write(json.dumps(value, allow_nan=False).encode() + b"\n")
            self.process.stdin.flush()
        except BrokenPipeError:
            self._died()

    def _died(self):
        self.alive = False
        code = self.process.wait()
        self.stderr.seek(0)
        message = self.stderr.read().decode(errors="replace").strip()
        self.stderr.close()
        raise RuntimeError(f"{self.exe} --serve failed ({code}): {message}")

    def _line(self, deadline):
        """The next line of stdout, or None when `deadline` (time.monotonic()) has passed."""
        while b"\n" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self.process.stdout], [], [], left)[0]:
                return None
            data = os.read(self.process.stdout.fileno(), 1 << 16)
            if not data:
                self._died()
            self.buffer += data
        line, self.buffer = self.buffer.split(b"\n", 1)
        return line

    def run(self, runs):
        if not self.alive:
            raise RuntimeError("this batch server has stopped: make a new one")
        timeout = _timeout(runs)
        deadline = time.monotonic() + timeout
        self._send(runs)
        results = []
        while len(results) < len(runs):
            line = self._line(deadline)
            if line is None:
                self.close(kill=True)
                return _hung(runs, results, timeout)
            results.append(json.loads(line))
        try:
            _same_runs(f"{self.exe} --serve", results, runs)
        except RuntimeError:
            self.close(kill=True)
            raise
        return results

    def close(self, kill=False):
        """Ends the process: the end of its stdin, or a kill (a hung FMU)."""
        self.alive = False
        if self.process.poll() is None:
            if kill:
                self.process.kill()
            else:
                try:
                    self.process.stdin.close()
                except OSError:
                    pass
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.stderr.close()


class UnsafeArchive(ValueError):
    """An archive entry that would land outside the folder it is unpacked into."""


def content_key(entries):
    """The content hash of (name, executable, bytes) entries: what the cache is keyed by, the same
    whatever the compression or the time stamps of the archive that carries them."""
    h = hashlib.sha256()
    for name, executable, data in sorted(entries):
        h.update(json.dumps([name, executable, len(data)]).encode())
        h.update(data)
    return h.hexdigest()


def _checked_name(name):
    """`name` as a relative path inside the folder, or UnsafeArchive naming the entry."""
    parts = [p for p in name.replace("\\", "/").split("/") if p not in ("", ".")]
    if (not parts or name.startswith(("/", "\\")) or ":" in parts[0] or ".." in parts
            or "\0" in name):
        raise UnsafeArchive(f"archive entry {name!r} would land outside its folder: refused")
    return os.path.join(*parts)


def read_entries(archive):
    """The (name, executable, bytes) files of a zip archive (bytes); an entry that is a symbolic
    link, absolute, or climbs out with `..` is refused before anything is written."""
    entries = []
    with zipfile.ZipFile(io.BytesIO(archive)) as z:
        for info in z.infolist():
            mode = info.external_attr >> 16
            if stat.S_ISLNK(mode):
                raise UnsafeArchive(f"archive entry {info.filename!r} is a symbolic link: refused")
            name = _checked_name(info.filename)
            if not info.is_dir():
                entries.append((name, bool(mode & 0o111), z.read(info)))
    return entries


def unpack_cached(archive, key=None, cache=None):
    """Unpacks a zip archive (bytes) once into CACHE/<content hash>/ and returns that folder.

    The files are written into a fresh folder beside it and renamed into place, so a folder under
    its hash is always complete, and two workers unpacking the same archive at once both end up
    with the same files. `key`, when given, must be the content hash (a corrupted transfer is
    refused).
    """
    entries = read_entries(archive)
    actual = content_key(entries)
    if key is not None and key != actual:
        raise ValueError(f"shipped study files: content hash {actual} where {key} was sent")
    cache = cache or os.environ.get(CACHE_ENV) or os.path.join(tempfile.gettempdir(), CACHE_NAME)
    os.makedirs(cache, exist_ok=True)
    final = os.path.join(cache, actual)
    if os.path.isdir(final):
        return final
    fresh = tempfile.mkdtemp(prefix=".unpacking-", dir=cache)
    root = os.path.realpath(fresh)
    try:
        for name, executable, data in entries:
            path = os.path.join(fresh, name)
            if os.path.commonpath([root, os.path.realpath(path)]) != root:
                raise UnsafeArchive(f"archive entry {name!r} would land outside its folder")
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "xb") as f:
                f.write(data)
            os.chmod(path, 0o755 if executable else 0o644)
        try:
            os.rename(fresh, final)
        except OSError:
            if not os.path.isdir(final):  # not another worker that was quicker
                raise
    finally:
        if os.path.isdir(fresh):
            shutil.rmtree(fresh, ignore_errors=True)
    return final


def study_files_plugin(key, archive, files):
    """A Dask worker plugin that carries a study's files (the zip `archive`, content hash `key`)
    to every worker, present and future, and unpacks them there once; `files` maps the roles
    ("batch", "controller", "plant") to paths inside the archive."""
    from distributed.diagnostics.plugin import WorkerPlugin

    class StudyFiles(WorkerPlugin):
        def __init__(self):
            self.key, self.archive, self.files, self.paths = key, archive, files, None

        def setup(self, worker):
            root = unpack_cached(self.archive, self.key)
            self.paths = {role: os.path.join(root, path) for role, path in self.files.items()}
            self.archive = None  # unpacked: the worker need not keep the bytes
            # Batch servers by (thread, plant mapping): a worker may run several threads.
            self.servers = {}

        def teardown(self, worker):
            for server in self.servers.values():
                server.close()
            self.servers = {}

    return StudyFiles()


def run_shipped_chunk(plugin_name, runs, plant_mapping=None):
    """`run_chunk`'s results on a Dask worker, with the batch binary and the FMUs (or the plant's
    system folder) its plugin `plugin_name` unpacked, through the worker's batch server."""
    from distributed import get_worker
    plugin = get_worker().plugins.get(plugin_name)
    if plugin is None or plugin.paths is None:
        raise RuntimeError(f"worker has not unpacked the study files ({plugin_name})")
    p = plugin.paths
    if "reference" in p:  # the reference CSV shipped with the files, at its path here
        runs = [{**r, "reference_csv": p["reference"]} for r in runs]
    key = (threading.get_ident(), json.dumps(plant_mapping, sort_keys=True))
    server = plugin.servers.get(key)
    if server is None or not server.alive:
        server = plugin.servers[key] = BatchServer(p["batch"], p["controller"], p["plant"],
                                                   plant_mapping, p.get("amplifier"))
    return server.run(runs)
