"""PNG figures of a results file: ranking, torques and speeds against the drive limits,
torque-speed operating points, and the robot with its bodies to scale in its environment
(plots_sketch.py)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .results import ResultsReader, Status


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(plt, fig, path: Path, title: str | None = None) -> Path:
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_ranking(reader: ResultsReader, out: Path) -> Path:
    plt = _plt()
    rows = reader.ranking
    fig, ax = plt.subplots(figsize=(8, 0.3 * len(rows) + 1.5))
    names = [n for n, _, _ in rows][::-1]
    values = [o if s == Status.OK.value and math.isfinite(o) else 0.0 for _, s, o in rows][::-1]
    colors = ["tab:blue" if s == Status.OK.value else "lightgray" for _, s, _ in rows][::-1]
    ax.barh(names, values, color=colors)
    for k, (_, s, _) in enumerate(rows[::-1]):
        if s != Status.OK.value:
            ax.text(0, k, f"  {s}", va="center", fontsize=8, color="dimgray")
    ax.set_xlabel("objective (drive-train and link mass, kg)")
    ax.set_title("ranking of structures")
    return _save(plt, fig, out / "ranking.png")


def _joint_grid(plt, n: int):
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.8 * rows), squeeze=False)
    for k in range(n, rows * cols):
        axes.flat[k].set_visible(False)
    return fig, axes.flat


def plot_drives(reader: ResultsReader, name: str, out: Path) -> list[Path]:
    plt = _plt()
    r = reader.structure(name)
    t = reader.trajectory["t"]
    n = r.q.shape[1]
    lim = r.limits
    paths = []
    for what, data, keys, unit in (("torques", r.tau, ("peak_torque", "rated_torque"), "N m | N"),
                                   ("speeds", r.qd, ("max_speed",), "rad/s | m/s")):
        fig, axes = _joint_grid(plt, n)
        for j, ax in enumerate(axes):
            if j >= n:
                break
            ax.plot(t, data[:, j], lw=1.2, label=what[:-1])
            for key, style in zip(keys, ("--", ":")):
                if key in lim:
                    ax.axhline(lim[key][j], ls=style, color="tab:red", lw=1, label=key)
                    ax.axhline(-lim[key][j], ls=style, color="tab:red", lw=1)
            ax.set_title(f"joint {j + 1}: {r.motor[j] if r.motor else ''}", fontsize=8)
            ax.set_xlabel("t (s)")
            ax.set_ylabel(unit)
        axes[0].legend(fontsize=7)
        paths.append(_save(plt, fig, out / f"{name}_{what}.png",
                           f"{name}: joint {what} against the selected drives' limits"))
    fig, axes = _joint_grid(plt, n)
    for j, ax in enumerate(axes):
        if j >= n:
            break
        ax.plot(np.abs(r.qd[:, j]), np.abs(r.tau[:, j]), ".", ms=2)
        if {"max_speed", "peak_torque"} <= set(lim):
            w, tp = lim["max_speed"][j], lim["peak_torque"][j]
            ax.plot([0, w, w], [tp, tp, 0], color="tab:red", lw=1, label="peak")
            if "rated_torque" in lim:
                ax.axhline(lim["rated_torque"][j], ls=":", color="tab:red", lw=1, label="rated")
        ax.set_xlabel("|speed|")
        ax.set_ylabel("|torque|")
        ax.set_title(f"joint {j + 1}", fontsize=8)
    axes[0].legend(fontsize=7)
    paths.append(_save(plt, fig, out / f"{name}_operating_points.png",
                       f"{name}: torque-speed operating points"))
    return paths


def plot_results(results, out_dir, names=None) -> list[Path]:
    reader = ResultsReader(results)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [plot_ranking(reader, out)]
    from .plots_pareto import plot_pareto

    front = plot_pareto(reader, out)         # multi-objective runs only
    if front is not None:
        paths.append(front)
    if names is None:
        names = [n for n, s, _ in reader.ranking if s == Status.OK.value][:1]
    for name in names:
        if reader.structure(name).status is not Status.OK:
            continue
        paths += plot_drives(reader, name, out)
        from .plots_sketch import plot_sketch

        paths.append(plot_sketch(reader, name, out))
        from .plots_accuracy import plot_accuracy

        acc = plot_accuracy(reader, name, out)     # tasks with accuracy: only
        if acc is not None:
            paths.append(acc)
    return paths
