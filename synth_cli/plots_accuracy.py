"""`synth plot`: the tool-point deviation over time with its parts (tasks with `accuracy:`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def plot_accuracy(reader, name: str, out: Path) -> Path | None:
    from .plots import _plt, _save

    r = reader.structure(name)
    rep = r.accuracy
    if rep is None:
        return None
    plt = _plt()
    t = np.asarray(reader.trajectory.get("t", np.arange(rep.deviation_m.size)), dtype=float)
    if t.size != rep.deviation_m.size:
        t = np.arange(rep.deviation_m.size, dtype=float)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for values, label in ((rep.deviation_m, "total (gears + links)"), (rep.gear_m, "gears"),
                          (rep.link_m, "link tubes"), (rep.payload_m, "payload-induced")):
        ax.plot(t, 1e3 * values, label=label)
    ax.axvline(t[rep.worst_sample], color="0.6", lw=0.8, ls="--")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tool-point deviation [mm]")
    ax.legend(fontsize=8)
    return _save(plt, fig, out / f"{name}_accuracy.png",
                 f"{name}: deviation (encoder {rep.encoder_error_m * 1e6:.0f} um, backlash "
                 f"{rep.backlash_m * 1e3:.2f} mm)")
