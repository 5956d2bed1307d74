"""What a finished tune says: the start point (identify's recommendation) against the tuned
controller, a convergence plot, and θ, e and u over time before and after on the nominal plant.

- `report.txt`: both controllers' objective, max error, p99 of the max error over the plant
  samples, RMS error, chattering, max |u| and the time at ±u_max, and the trials per status;
- `convergence.png`: every feasible trial's objective and the best so far, by trial;
- `before_after.csv` / `before_after.png`: the nominal plant's loop with each controller.
"""
import math
import os

import numpy as np

from . import tasks
from .execute import batch_exe
from .tune import best_trial

ROWS = [("objective", "objective", ""), ("max error", "max_error", "deg"),
        ("p99 max error over the samples", "p99_max_error", "deg"),
        ("RMS error (worst sample)", "rms_error", "deg"),
        ("sign changes of u", "sign_changes_per_s", "1/s"),
        ("total variation of u", "variation_per_s", "V/s"),
        ("max |u|", "max_u", "V"), ("time at +-u_max", "time_saturated", "s")]


def summary(tune, trials):
    start, best = trials[0], best_trial(trials)
    robust = tune.robust if tune.robust != "worst" else "worst case"
    objective = " + ".join(f"{w:g}*{m}" if w != 1 else m for m, w in tune.weights.items())
    lines = [f"tune of {tune.study.name}: {len(trials)} trials, {len(tune.study.runs())} plant "
             f"sample(s) each; objective {objective}, {robust} over the samples",
             "design variables: " + "; ".join(v.describe() for v in tune.variables)]
    if tune.constraints:
        lines.append("constraints (worst sample): " + ", ".join(
            f"{k} <= {v:g}" for k, v in tune.constraints.items()))
    statuses = sorted({t["status"] for t in trials})
    lines.append("trials: " + ", ".join(f"{s} {sum(t['status'] == s for t in trials)}"
                                        for s in statuses))
    lines.append(f"{'':<34}{'start (trial 0)':>18}{'tuned (trial ' + str(best['trial']) + ')':>20}")
    for label, key, unit in ROWS:
        text = f"{label}" + (f" [{unit}]" if unit else "")

        def cell(t):
            x = t.get(key)
            return f"{x:.6g}" if isinstance(x, float) and math.isfinite(x) else t["status"]
        lines.append(f"{text:<34}{cell(start):>18}{cell(best):>20}")
    for v in tune.variables:
        lines.append(f"{v.name:<34}{start['point'][v.name]:>18.6g}{best['point'][v.name]:>20.6g}")
    return "\n".join(lines) + "\n"


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def convergence(trials, path):
    plt = _plt()
    ok = [t for t in trials if t["status"] == "ok"]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.semilogy([t["trial"] for t in ok], [t["objective"] for t in ok], ".", color="0.6",
                label="feasible trial")
    best, xs, ys = math.inf, [], []
    for t in trials:
        if t["status"] == "ok":
            best = min(best, t["objective"])
        if math.isfinite(best):
            xs.append(t["trial"])
            ys.append(best)
    ax.semilogy(xs, ys, "-", color="C0", label="best so far")
    ax.set_xlabel("trial")
    ax.set_ylabel("objective")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def before_after(tune, trials, out, plots=True):
    """Reruns trial 0 and the best trial on the nominal plant (the study's fixed plant
    parameters, no sample) with their traces."""
    fmus = tune.study.fmus
    paths = {}
    for label, trial in (("before", trials[0]), ("after", best_trial(trials))):
        run = dict(tune.runs_of(trial["point"])[0])
        run["plant"] = dict(tune.study.fixed["plant"])
        run["trace"] = paths[label] = os.path.join(out, f"{label}.csv")
        tasks.run_chunk(batch_exe(), fmus["controller"], fmus["plant"], [run],
                        tune.study.mapping, fmus.get("amplifier"))
    if not plots:
        return paths
    plt = _plt()
    deg = 180 / math.pi
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for label, style in (("before", "-"), ("after", "-")):
        d = np.genfromtxt(paths[label], delimiter=",", names=True)
        name = "start (identify)" if label == "before" else "tuned"
        if label == "before":
            axes[0].plot(d["t"], d["theta_d"] * deg, color="k", lw=0.8, label="theta_d")
        axes[0].plot(d["t"], d["theta"] * deg, style, label=f"theta, {name}")
        axes[1].plot(d["t"], d["e"] * deg, label=name)
        axes[2].plot(d["t"], d["u"], label=name, lw=0.7)
    axes[0].set_ylabel("angle [deg]")
    axes[1].set_ylabel("e [deg]")
    axes[2].set_ylabel("u [V]")
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        ax.legend(fontsize=7)
    axes[0].set_title(f"tune of {tune.study.name}: the nominal plant before and after", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "before_after.png"), dpi=110)
    plt.close(fig)
    return paths


def write_tune_report(tune, trials, out, plots=True):
    text = summary(tune, trials)
    with open(os.path.join(out, "report.txt"), "w") as f:
        f.write(text)
    if plots:
        convergence(trials, os.path.join(out, "convergence.png"))
    before_after(tune, trials, out, plots)
    return text
