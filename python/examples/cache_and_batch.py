#!/usr/bin/env python3
"""The Gaussian cache and query batching sweeps from Python.

Runs power/sweeps/cache.json and power/sweeps/batch.json through gleanmer_vp.sweep, which runs
`gleanmer-vp sweep --file ...`: the numbers are the command line's, digit for digit. Prints one
table per sweep (each metric and its ratio to the baseline point) and, if matplotlib is
importable, plots the ratios next to the paper's claimed range.

    PYTHONPATH=build/ci/python python3 python/examples/cache_and_batch.py --frames 20
"""

import argparse
import json
import os
import sys

import gleanmer_vp

SWEEPS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "power", "sweeps")


def table(name, rows, metrics):
    base = next(r for r in rows if r["baseline"])
    setting_keys = list(rows[0]["settings"])
    head = ["point"] + metrics
    lines = [" | ".join(head), " | ".join("---" for _ in head)]
    for r in rows:
        cells = [", ".join(f"{k}={r[k]}" for k in setting_keys)]
        for m in metrics:
            v, b = r[m], base[m]
            ratio = f" (x{v / b:.3g})" if v is not None and b else ""
            cells.append("-" if v is None else f"{v:.6g}{ratio}")
        lines.append(" | ".join(cells))
    return f"## {name}\n" + "\n".join(lines)


def plot(results, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib is not installed: no plot)")
        return
    fig, axes = plt.subplots(1, len(results), figsize=(6 * len(results), 4), squeeze=False)
    for ax, (name, spec, rows) in zip(axes[0], results):
        base = next(r for r in rows if r["baseline"])
        ranges = spec.get("paper", {}).get("ratio_range", {})
        metrics = list(ranges) or spec["metrics"][:2]
        for i, r in enumerate(r for r in rows if not r["baseline"]):
            ratios = [r[m] / base[m] if r[m] is not None and base[m] else 0 for m in metrics]
            ax.bar([j + 0.35 * i for j in range(len(metrics))], ratios, width=0.35, label=r["point"])
        for j, m in enumerate(metrics):
            if m in ranges:
                ax.vlines(j, *ranges[m], colors="k", linewidth=3, label="paper" if j == 0 else None)
        ax.set_xticks(range(len(metrics)), metrics)
        ax.set_ylabel("ratio to the baseline")
        ax.set_title(name)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    print(f"plot: {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=None, help="scenario of every run (default: the files')")
    ap.add_argument("--frames", type=int, default=None, help="frames per run (default: all)")
    ap.add_argument("--jobs", type=int, default=2, help="runs at once (default 2)")
    ap.add_argument("--plot", default="cache_and_batch.png", help="plot file (needs matplotlib)")
    ap.add_argument("--json", default=None, help="also write the rows' metrics to this JSON file")
    a = ap.parse_args()
    results = []
    for name in ("cache", "batch"):
        path = os.path.normpath(os.path.join(SWEEPS, f"{name}.json"))
        with open(path, encoding="utf-8") as f:
            spec = json.load(f)
        try:
            rows = gleanmer_vp.sweep(file=path, scenario=a.scenario or spec["scenario"],
                                     frames=a.frames, jobs=a.jobs)
        except gleanmer_vp.GleanmerError as e:
            print(f"{name}: {e}", file=sys.stderr)
            return 1
        print(table(f"{name} ({spec['description']})", rows, spec["metrics"]))
        print(f"paper: {spec['paper']['claim']}\n")
        results.append((name, spec, rows))
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump({name: [{k: v for k, v in r.items() if k not in ("report", "summary")}
                              for r in rows] for name, _, rows in results}, f, indent=1)
    plot(results, a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
