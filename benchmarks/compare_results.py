"""Compare two results files of the same task: the same-answers criterion of the performance
work (not a test).

    .venv/bin/python benchmarks/compare_results.py baseline.h5 new.h5

Prints the share of structures that keep their status, the relative objective differences of
the structures ok in both (median, max, how many better / worse in the new file), the structures
whose status changed, and whether the five best structures are the same (as a set and in order).
"""

from __future__ import annotations

import argparse
import json

import h5py
import numpy as np


def read(path: str) -> tuple[dict[str, tuple[str, float, str]], list[str]]:
    with h5py.File(path, "r") as f:
        rows = {name: (str(g.attrs["status"]), float(g.attrs["objective"]),
                       str(g.attrs.get("message", "")))
                for name, g in f["structures"].items()}
        ranking = [n.decode() if isinstance(n, bytes) else str(n) for n in f["ranking/names"][()]]
    return rows, ranking


def compare(old_path: str, new_path: str) -> dict:
    old, old_rank = read(old_path)
    new, new_rank = read(new_path)
    common = sorted(set(old) & set(new))
    same = [n for n in common if old[n][0] == new[n][0]]
    changed = [(n, old[n][0], new[n][0], new[n][2]) for n in common if old[n][0] != new[n][0]]
    rel = {n: (new[n][1] - old[n][1]) / abs(old[n][1]) for n in common
           if old[n][0] == new[n][0] == "ok" and old[n][1] != 0}
    diffs = np.array(list(rel.values())) if rel else np.zeros(0)
    top_old = [n for n in old_rank if old[n][0] == "ok"][:5]
    top_new = [n for n in new_rank if new[n][0] == "ok"][:5]
    return {"structures": len(common), "same_status": len(same),
            "same_status_share": len(same) / max(len(common), 1),
            "status_changes": changed,
            "ok_both": len(rel),
            "objective_rel_diff_median": float(np.median(np.abs(diffs))) if rel else 0.0,
            "objective_rel_diff_max": float(np.abs(diffs).max()) if rel else 0.0,
            "better": int((diffs < -1e-9).sum()), "worse": int((diffs > 1e-9).sum()),
            "largest": sorted(rel.items(), key=lambda kv: -abs(kv[1]))[:5],
            "top5_old": top_old, "top5_new": top_new,
            "top5_same_set": set(top_old) == set(top_new), "top5_same_order": top_old == top_new,
            "counts_old": _counts(old),
            "counts_new": _counts(new)}


def _counts(rows) -> dict[str, int]:
    out: dict[str, int] = {}
    for status, _, _ in rows.values():
        out[status] = out.get(status, 0) + 1
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("baseline")
    parser.add_argument("new")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args()
    c = compare(args.baseline, args.new)
    if args.json:
        print(json.dumps(c, indent=1))
        return
    print(f"structures {c['structures']}: status kept {c['same_status']} "
          f"({100 * c['same_status_share']:.1f} %); old {c['counts_old']}, new {c['counts_new']}")
    for name, a, b, msg in c["status_changes"]:
        print(f"  {name}: {a} -> {b} {msg}")
    print(f"objectives of {c['ok_both']} ok in both: median |rel diff| "
          f"{c['objective_rel_diff_median']:.2e}, max {c['objective_rel_diff_max']:.2e}, "
          f"{c['better']} better, {c['worse']} worse")
    for name, d in c["largest"]:
        if abs(d) > 1e-6:
            print(f"  {name}: {d:+.3e}")
    print(f"top 5 same set: {c['top5_same_set']}, same order: {c['top5_same_order']}")
    print(f"  old {c['top5_old']}\n  new {c['top5_new']}")


if __name__ == "__main__":
    main()
