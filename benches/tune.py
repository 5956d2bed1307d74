"""Speed of the tuner (studies/runner/tune.py), on the own nonlinear plant's 40 s loop:

0. the machine's ceiling: the throughput of two batch processes at once against one, no Dask;
1. trials per second of the same 48-trial tune on an embedded LocalCluster of 1 and of 2
   workers (trials running only, from the first worker up; the target on 2 idle cores is
   2 workers >= 1.7x 1 worker), and of the same tune over 10 plant samples;
2. the wall time of a 200-trial tune (J1, D1, lambda_d, gamma; batches of 8) on 2 workers,
   cluster start-up included (target <= 60 s on 2 cores);
3. the wall time of a robust tune, 200 trials x 50 plants of Study 2's ±30 % Monte Carlo,
   on 2 workers (target <= 5 min).

Run: .venv/bin/python benches/tune.py [--quick]   (after `cargo xtask fmu` and
`cargo build --release -p closed-loop`). --quick (`cargo xtask test`) leaves out the 10-plant
tune of (1) and the robust tune (3): 15 s instead of 4 min. On a machine shared with other work
the numbers move: read the ratios.
"""
import os
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "studies"))
from runner import tasks  # noqa: E402
from runner.execute import batch_exe  # noqa: E402
from runner.tune import Tune, run_tune  # noqa: E402

UNCERTAIN = ["beta_e", "Ps", "Ct", "Q_nom", "b", "m_piston", "J_link", "m_load", "V01", "V02"]


def own_plant(budget, samples=0, seed=1):
    data = {"study": {"name": "bench", "laws": ["TSMCSPO"]},
            "controller": {"parameters": {"reference": 1, "u_max": 10.0, "switching": 2,
                                          "eps_c": 0.2, "gamma": 1.0, "lambda_d": 10.0,
                                          "J1": 1.240853e-2, "D1": 8.292013}},
            "plant": {"parameters": {"model": 2}},
            "scenario": {"t_end": 40.0, "h": 0.002, "encoder": True, "window": [1.0, 25.0]},
            # patience = budget: the benchmark runs its whole budget.
            "tune": {"budget": budget, "batch": 8, "seed": seed, "patience": budget,
                     "robust": "p99" if samples else "worst",
                     "variables": {"J1": {}, "D1": {}, "lambda_d": {}, "gamma": {}}}}
    if samples:
        data["vary"] = {"sample": {"method": "monte_carlo", "n": samples, "seed": 20190601,
                                   "parameters": {f"plant.{p}": {"relative": 0.3}
                                                  for p in UNCERTAIN}}}
    return Tune(os.path.join(ROOT, "studies", "bench.toml"), data)


def timed(budget, workers, samples=0):
    stats = {}
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        trials = run_tune(own_plant(budget, samples), out, workers=workers, progress=False,
                          stats=stats)
        wall = time.perf_counter() - start
    best = min(t["objective"] for t in trials if t["status"] == "ok")
    return stats, wall, best, trials


def machine_ceiling(fmus, run, runs=24, repeat=5):
    """What two cores give this very workload with no Dask and no runner: `runs` copies of the
    batch run `run` in one batch process, against half of them in each of two processes at
    once; best of `repeat`. A shared VM's second core can give much less than a second core's
    worth (seen here: from 1.0x to 1.96x within one hour), and no scheduler can beat this."""
    batch = [dict(run, id=str(i)) for i in range(runs)]

    def chunk(part):
        tasks.run_chunk(batch_exe(), fmus["controller"], fmus["plant"], part)

    def one():
        start = time.perf_counter()
        chunk(batch)
        return time.perf_counter() - start

    def two():
        halves = [threading.Thread(target=chunk, args=(batch[k::2],)) for k in (0, 1)]
        start = time.perf_counter()
        for t in halves:
            t.start()
        for t in halves:
            t.join()
        return time.perf_counter() - start

    # Alternately, so that both see the same moments of a host whose load moves.
    times = [(one(), two()) for _ in range(repeat)]
    return min(t for t, _ in times) / min(t for _, t in times)


def main():
    start = own_plant(1)
    ceiling = machine_ceiling(start.study.fmus, start.runs_of(start.start_point())[0])
    print(f"this machine now: 2 batch processes at once / 1 = {ceiling:.2f}x the throughput "
          f"(the ceiling of any 2-worker ratio below; 2.0 on 2 idle cores)")
    rates = {}
    for workers in (1, 2):
        stats, wall, _, _ = timed(48, workers)
        rates[workers] = stats["trials"] / stats["seconds"]
        print(f"48-trial tune on {workers} worker(s): {stats['trials']} trials in "
              f"{stats['seconds']:.2f} s running = {rates[workers]:.2f} trials/s "
              f"(wall {wall:.1f} s with the cluster's start)")
    print(f"2 workers / 1 worker: {rates[2] / rates[1]:.2f}x (target >= 1.7 on 2 idle cores), "
          f"{rates[2] / rates[1] / ceiling:.0%} of the machine's ceiling")
    quick = "--quick" in sys.argv
    # The same over 10 plant samples (a robust tune's form): a generation is 80 runs, and the
    # per-generation costs (a batch process per chunk, Dask's round trip) weigh 10 times less.
    if not quick:
        robust = {}
        for workers in (1, 2):
            stats, _, _, _ = timed(48, workers, samples=10)
            robust[workers] = stats["trials"] / stats["seconds"]
        print(f"48-trial tune x 10 plants: {robust[1]:.2f} / {robust[2]:.2f} trials/s on 1 / 2 "
              f"workers = {robust[2] / robust[1]:.2f}x")
    stats, wall, best, trials = timed(200, 2)
    print(f"200-trial tune of the own plant on 2 workers: {wall:.1f} s wall "
          f"(target <= 60 s), {len(trials)} trials, max error {trials[0]['objective']:.5f} -> "
          f"{best:.5f} deg")
    if quick:
        return
    stats, wall, best, trials = timed(200, 2, samples=50)
    print(f"robust tune, 200 trials x 50 plants on 2 workers: {wall:.1f} s wall "
          f"(target <= 300 s), {stats['runs']} runs = {stats['runs'] / stats['seconds']:.1f} "
          f"runs/s, p99 max error {trials[0]['objective']:.5f} -> {best:.5f} deg")


if __name__ == "__main__":
    main()
