"""What a finished study says: a summary per law, and the pictures written beside results.csv.

- `summary.txt`: runs per status and the percentiles of every metric, per law;
- `heatmap_max_error.png`: max error over the two grid parameters, one panel per law
  (a study with exactly two grid axes and no sampling);
- `hist_<metric>.png`: the distribution of each metric per law with its 50th/90th/99th
  percentiles (studies of at least 10 runs per law);
- `worst_<law>.csv` / `worst_<law>.png`: the time series of each law's worst run (largest max
  error), rerun through the batch command with its trace.
"""
import math
import os
import textwrap

import numpy as np

from . import tasks
from .execute import METRICS, UNITS, batch_exe

PERCENTILES = (50, 90, 99)


def _finite(values):
    return np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)


def summary(study, rows):
    """Text: per law, runs per status and percentiles (numpy's linear interpolation) of each
    metric over the runs that have it."""
    lines = [f"study {study.name}: {len(rows)} runs"]
    for law in study.laws:
        mine = [r for r in rows if r["law"] == law]
        statuses = sorted({r["status"] for r in mine})
        counts = ", ".join(f"{s} {sum(r['status'] == s for r in mine)}" for s in statuses)
        lines.append(f"{law}: {len(mine)} runs ({counts})")
        for m in METRICS:
            v = _finite(r[m] for r in mine)
            if v.size:
                p = "  ".join(f"p{q} {np.percentile(v, q):.5g}" for q in PERCENTILES)
                lines.append(f"  {m + ' [' + UNITS[m] + ']':<22} {p}  max {v.max():.5g}")
    return "\n".join(lines) + "\n"


def percentile(rows, law, metric, q):
    v = _finite(r[metric] for r in rows if r["law"] == law)
    return float(np.percentile(v, q)) if v.size else math.nan


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def heatmap(study, rows, path):
    plt = _plt()
    (xa, xs), (ya, ys) = list(study.grid.items())
    fig, axes = plt.subplots(1, len(study.laws), figsize=(5 * len(study.laws), 4), squeeze=False)
    grids = []
    for law in study.laws:
        z = np.full((len(ys), len(xs)), np.nan)
        for r in rows:
            if r["law"] == law and r["max_error"] is not None:
                z[ys.index(r[ya]), xs.index(r[xa])] = r["max_error"]
        grids.append(z)
    vmax = np.nanmax([np.nanmax(z) for z in grids]) if any(np.isfinite(z).any() for z in grids) else 1
    for ax, law, z in zip(axes[0], study.laws, grids):
        im = ax.pcolormesh(xs, ys, z, shading="nearest", vmin=0, vmax=vmax, cmap="viridis")
        ax.set_title(f"{law}: max error [deg]")
        ax.set_xlabel(xa)
        ax.set_ylabel(ya)
        for axis, name, set_scale in ((ax.xaxis, xa, ax.set_xscale), (ax.yaxis, ya, ax.set_yscale)):
            if name in study.log_axes:
                from matplotlib.ticker import LogLocator, LogFormatterSciNotation, NullFormatter
                set_scale("log")
                axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
                axis.set_major_formatter(LogFormatterSciNotation(labelOnlyBase=False))
                axis.set_minor_formatter(NullFormatter())
        fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def histograms(study, rows, out):
    plt = _plt()
    for m in METRICS:
        fig, ax = plt.subplots(figsize=(6, 4))
        for law, color in zip(study.laws, plt.rcParams["axes.prop_cycle"].by_key()["color"]):
            v = _finite(r[m] for r in rows if r["law"] == law)
            if not v.size:
                continue
            ax.hist(v, bins=40, alpha=0.5, color=color, label=law)
            for q, style in zip(PERCENTILES, (":", "--", "-")):
                ax.axvline(np.percentile(v, q), color=color, linestyle=style,
                           label=f"{law} p{q} = {np.percentile(v, q):.4g}")
        ax.set_xlabel(f"{m} [{UNITS[m]}]")
        ax.set_ylabel("runs")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"hist_{m}.png"), dpi=110)
        plt.close(fig)


def worst_runs(study, runs, rows, out, plots=True):
    """Reruns each law's worst run with its trace; returns {law: row}."""
    worst = {}
    for law in study.laws:
        mine = [r for r in rows if r["law"] == law and r["max_error"] is not None]
        if not mine:
            continue
        row = max(mine, key=lambda r: r["max_error"])
        run = dict(runs[row["run"]]["batch"])
        run["trace"] = os.path.join(out, f"worst_{law}.csv")
        tasks.run_chunk(batch_exe(), study.fmus["controller"], study.fmus["plant"], [run],
                        study.mapping, study.fmus.get("amplifier"))
        worst[law] = row
        if plots:
            _plot_trace(run["trace"], f"{law}, worst run #{row['run']}: " + ", ".join(
                f"{k} = {row[k]:.4g}" for k in study.varied), run["trace"][:-4] + ".png")
    return worst


def _plot_trace(csv_path, title, path):
    plt = _plt()
    data = np.genfromtxt(csv_path, delimiter=",", names=True)
    deg = 180 / math.pi
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    axes[0].plot(data["t"], data["theta_d"] * deg, label="theta_d")
    axes[0].plot(data["t"], data["theta"] * deg, label="theta", linestyle="--")
    axes[0].set_ylabel("angle [deg]")
    axes[0].legend()
    axes[1].plot(data["t"], data["e"] * deg)
    axes[1].set_ylabel("e = theta - theta_d [deg]")
    axes[2].plot(data["t"], data["u"])
    axes[2].set_ylabel("u [V]")
    axes[2].set_xlabel("t [s]")
    axes[0].set_title("\n".join(textwrap.wrap(title, 110)), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_report(study, runs, rows, out, plots=True):
    text = summary(study, rows)
    with open(os.path.join(out, "summary.txt"), "w") as f:
        f.write(text)
    if plots:
        if len(study.grid) == 2 and not study.sampled:
            heatmap(study, rows, os.path.join(out, "heatmap_max_error.png"))
        if len(rows) >= 10 * len(study.laws):
            histograms(study, rows, out)
    worst_runs(study, runs, rows, out, plots)
    return text
