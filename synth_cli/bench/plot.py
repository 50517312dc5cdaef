"""The two-panel figure like the paper's Fig. 4, drawn from the JSON document."""

from __future__ import annotations

from pathlib import Path

STYLE = {"invdyn": "-", "regmult": "--", "regmult_batched": ":", "pinocchio": "-."}
LABEL = {"invdyn": "InvDyn (compiled)", "regmult": "RegMult",
         "regmult_batched": "RegMult batched", "pinocchio": "Pinocchio RNEA loop"}


def figure(doc: dict, path: str | Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for c, (name, r) in zip(colors, doc["robots"].items()):
        for m, series in r["methods"].items():
            left.loglog(r["iterations"], series["median_s"], STYLE.get(m, "-"), color=c,
                        marker=".", label=f"{name} {LABEL.get(m, m)}")
    left.set_xlabel("delta iterations k")
    left.set_ylabel("total time in s")
    left.set_title(f"N_T = {doc['config']['samples']}")
    left.grid(True, which="both", alpha=0.3)
    left.legend(fontsize=6, ncol=2)
    sw = doc.get("ratio_sweep")
    if sw:
        for c, k in zip(colors, sw["iterations"]):
            for m, per_k in sw["ratios"].items():
                right.semilogx(sw["samples"], [100 * x for x in per_k[str(k)]],
                               STYLE.get(m, "-"), color=c, marker=".",
                               label=f"{LABEL.get(m, m)}, k = {k}")
        right.axhline(100, color="k", lw=0.8)
        right.set_title(f"{sw['robot']}: time relative to InvDyn")
        right.legend(fontsize=7)
    right.set_xlabel("trajectory samples N_T")
    right.set_ylabel("time ratio in %")
    right.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
