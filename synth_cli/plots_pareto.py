"""The Pareto fronts of a multi-objective results file in one figure: each structure's front
(labelled) and the global front across structures."""

from __future__ import annotations

from pathlib import Path

from .pareto import unit
from .results import ResultsReader, Status


def _label(name: str) -> str:
    return f"{name} ({unit(name)})" if unit(name) else name


def plot_pareto(reader: ResultsReader, out: Path) -> Path | None:
    """pareto.png, or None when the file has no front (one objective)."""
    g = reader.global_front()
    if g is None:
        return None
    from .plots import _plt, _save

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 5))
    a, b = (0, 1) if len(g.objectives) > 1 else (0, 0)
    for name, status, _ in reader.ranking:
        if status != Status.OK.value:
            continue
        f = reader.structure(name).pareto
        if f is None or not len(f):
            continue
        ax.plot(f.values[:, a], f.values[:, b], "o-", ms=3, lw=0.8, alpha=0.7, label=name)
    ax.step(g.values[:, a], g.values[:, b], where="post", color="black", lw=1.5, zorder=3,
            label="global front")
    ax.plot(g.values[:, a], g.values[:, b], "o", ms=6, mfc="none", color="black", zorder=3)
    for k, s in enumerate(g.structure):
        if k == 0 or s != g.structure[k - 1]:
            ax.annotate(s, (g.values[k, a], g.values[k, b]), textcoords="offset points",
                        xytext=(6, 6), fontsize=8)
    ax.set_xlabel(_label(g.objectives[a]))
    ax.set_ylabel(_label(g.objectives[b]))
    ax.set_title("Pareto fronts per structure and across structures")
    ax.legend(fontsize=7, ncol=2)
    return _save(plt, fig, out / "pareto.png")
