"""A/B of the accuracy model's loop-3 path (`ToolDeflection.worst`) in ONE process: this tree's
against the one of an earlier revision, inside loop 3's whole evaluation (so both see the same
machine state; separate processes on the shared machine differ by more than the change).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/accuracy_ab.py [--rev 70214e0] [--repeats 5]

Case as in loop3.py (lwr, N_T = 1000, 3 kg payload, 2000 random designs, stress on, float64,
1 thread). Rates are designs/s from the thread's CPU time (best of the repeats, interleaved);
"extra" is the accuracy model's cost per 64-design block over the rate without it. The old
`worst` is taken from `git show REV:synth_cli/stiffness/model.py` (it may use only numpy and
`twist_from`, true for 70214e0); this tree's `worst` runs twice, on numpy (fused=False) and
with the compiled gear pass (fused=True, `stiffness/fused.py`).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import textwrap
from dataclasses import replace
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")          # before numpy loads OpenBLAS

import numpy as np  # noqa: E402
from loop3 import rate, trajectory  # noqa: E402
from synth_cli.catalog import load_catalogs  # noqa: E402
from synth_cli.regressors import regressor_stack  # noqa: E402
from synth_cli.robots import reference_chain  # noqa: E402
from synth_cli.selection import Payload, SelectionSettings, design_problem  # noqa: E402
from synth_cli.selection.settings import Accuracy  # noqa: E402
from synth_cli.stiffness import model  # noqa: E402
from synth_cli.stiffness.curve import twist_from  # noqa: E402


def old_worst(rev: str):
    root = Path(__file__).resolve().parents[1]
    src = subprocess.run(["git", "-C", str(root), "show", f"{rev}:synth_cli/stiffness/model.py"],
                         capture_output=True, text=True, check=True).stdout
    body = src[src.index("    def worst(self"):src.index("    def _coefficients(self")]
    ns = {"np": np, "twist_from": twist_from}
    exec(textwrap.dedent(body), ns)
    return ns["worst"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rev", default="70214e0")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    this = model.ToolDeflection.worst
    variants = {args.rev: old_worst(args.rev),
                "this tree, numpy": lambda *a, **k: this(*a, fused=False, **k),
                "this tree, fused kernel": lambda *a, **k: this(*a, fused=True, **k)}
    chain = reference_chain("lwr")
    t, q, qd, qdd = trajectory(chain.n, 1000)
    stack = regressor_stack(chain, chain.rho_vector(), q, qd, qdd, [0, 0, -9.81], t)
    cat, base, payload = load_catalogs(), SelectionSettings(), Payload(3.0)
    off = design_problem(stack, cat, payload, base)
    cases = {"deviation": design_problem(stack, cat, payload, replace(
                 base, accuracy=Accuracy(max_deviation_m=1e-3))),
             "deviation + payload": design_problem(stack, cat, payload, replace(
                 base, accuracy=Accuracy(max_deviation_m=1e-3, max_payload_deviation_m=5e-4)))}
    X = np.random.default_rng(0).integers(0, off.space.upper, size=(2000, off.space.n_genes))
    load0 = os.getloadavg()[0]
    best = {}
    for _ in range(args.repeats):
        best["off"] = max(best.get("off", 0), rate(off, X, 1, cpu=True)[1])
        for name, worst in variants.items():
            model.ToolDeflection.worst = worst
            for label, pr in cases.items():
                key = (name, label)
                best[key] = max(best.get(key, 0), rate(pr, X, 1, cpu=True)[1])
    model.ToolDeflection.worst = this
    print(f"load average {load0:.1f} before, {os.getloadavg()[0]:.1f} after; best of "
          f"{args.repeats}, thread CPU time; off: {best['off']:,.0f} designs/s")
    print("| worst() of | accuracy | designs/s | on / off | extra per 64 designs |")
    print("|---|---|---|---|---|")
    for key, v in best.items():
        if key != "off":
            extra = 64e3 / v - 64e3 / best["off"]
            print(f"| {key[0]} | {key[1]} | {v:,.0f} | {v / best['off']:.2f} | {extra:.2f} ms |")


if __name__ == "__main__":
    main()
