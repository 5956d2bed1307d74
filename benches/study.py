"""Throughput of robustness studies (studies/runner), printed side by side:

1. the native master's single loop: `closed-loop bench`, the nonlinear plant's 40 s loop,
   best of 5, as runs per second;
2. the batch command a worker calls (`closed-loop-batch`): 40 runs of that same loop in one
   chunk, serially in one process, best of 3, as runs per second; the target is a cost per run
   within 1.5x of (1);
3. the same 240-run study (studies/beta_mass.toml) on an embedded LocalCluster of 1 and of 2
   workers (automatic chunks), runs per second from the first worker to the last result; the
   target on a 2-core machine is 2 workers >= 1.7x 1 worker, beside the machine's ceiling at
   that moment (two batch processes at once against one, no Dask: benches/tune.py).

Run: .venv/bin/python benches/study.py   (after `cargo xtask fmu` and
`cargo build --release -p closed-loop`). On a machine shared with other work the numbers move;
the ratios are what to read.
"""
import os
import re
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "fmu-test"))
sys.path.insert(0, os.path.join(ROOT, "studies"))
from loop_helpers import native  # noqa: E402
from runner import Study, run_study  # noqa: E402
from runner import tasks  # noqa: E402
from runner.execute import batch_exe  # noqa: E402
from tune import machine_ceiling  # noqa: E402  (benches/tune.py, beside this file)

STUDY = os.path.join(ROOT, "studies", "beta_mass.toml")


def main():
    bench = native("bench", "--repeat", "5")
    loop_s = float(re.findall(r"nonlinear plant.*best of \d+: ([\d.]+) s", bench)[0])
    native_rate = 1.0 / loop_s
    print(f"native master, one 40 s loop on the nonlinear plant: {loop_s * 1e3:.1f} ms "
          f"= {native_rate:.1f} runs/s")

    study = Study(STUDY)
    # `closed-loop bench`'s nonlinear loop (master/src/main.rs: Section 5, lambda_d = 10,
    # J1 = 2e-3, D1 = 8), 40 times over.
    same = dict(study.runs()[0]["batch"], window=[1.0, 25.0])
    same["controller"] = {"controller": 4, "reference": 1, "lambda_d": 10.0, "u_max": 10.0,
                          "switching": 2, "eps_c": 0.2, "gamma": 1.0, "J1": 2e-3, "D1": 8.0}
    same["plant"] = {"model": 2}
    runs = [dict(same, id=str(i)) for i in range(40)]
    per_run, chunk = [], []
    for _ in range(3):
        start = time.perf_counter()
        results = tasks.run_chunk(batch_exe(), study.fmus["controller"], study.fmus["plant"], runs)
        chunk.append(time.perf_counter() - start)
        per_run += [r["seconds"] for r in results]
    best_run = min(per_run)
    batch_rate = len(runs) / min(chunk)
    print(f"closed-loop-batch, the same loop {len(runs)} times in one chunk (best of 3): "
          f"{min(chunk):.3f} s = {batch_rate:.1f} runs/s per worker, start-up and FMU loading "
          f"included; its best run {best_run * 1e3:.1f} ms = {best_run / loop_s:.2f}x the native "
          f"loop (target <= 1.5); whole chunk per run / native loop = "
          f"{native_rate / batch_rate:.2f}")

    ceiling = machine_ceiling(study.fmus, same)
    print(f"this machine now: 2 batch processes at once / 1 = {ceiling:.2f}x the throughput "
          f"(the ceiling of the 2-worker ratio below; 2.0 on 2 idle cores)")
    print(f"studies/beta_mass.toml: {len(study.runs())} runs")
    rates = {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as out:
            stats = {}
            run_study(study, out, workers=workers, progress=False, stats=stats)
            rates[workers] = stats["runs"] / stats["seconds"]
            print(f"LocalCluster of {workers} worker(s), {stats['runs']} runs: "
                  f"{stats['seconds']:.2f} s = {rates[workers]:.1f} runs/s "
                  f"({rates[workers] / workers:.1f} per worker)")
    print(f"2 workers / 1 worker = {rates[2] / rates[1]:.2f} (target >= 1.7 on 2 cores), "
          f"{rates[2] / rates[1] / ceiling:.0%} of the machine's ceiling")


if __name__ == "__main__":
    main()
