#!/usr/bin/python3
"""Draws the charts of a stability study from the STUDY_charts.json that vmls bench writes
beside STUDY.csv: one PNG per chart, y against x with one line per value of the series column.
Usage: bench/plot_stability.py out/stability/STUDY_charts.json (needs python3-matplotlib)."""
import csv
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    spec_path = pathlib.Path(sys.argv[1])
    spec = json.loads(spec_path.read_text())
    folder = spec_path.parent
    rows = list(csv.DictReader(open(folder / spec["csv"])))
    for c in spec["charts"]:
        chosen = [r for r in rows if not c["filter_column"] or r.get(c["filter_column"]) == c["filter_value"]]
        series = {}
        for r in chosen:
            series.setdefault(r.get(c["series"], "") if c["series"] else "", []).append(r)
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for name, rs in series.items():
            pts = sorted((number(r[c["x"]]), number(r[c["y"]])) for r in rs)
            pts = [(x, y) for x, y in pts if not (math.isnan(x) or math.isnan(y))]
            if c["log_y"]:
                pts = [(x, max(y, 1e-12)) for x, y in pts]
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", ms=3, label=name or None)
        if c["log_x"]:
            ax.set_xscale("log")
        if c["log_y"]:
            ax.set_yscale("log")
        ax.set_xlabel(c["x"])
        ax.set_ylabel(c["y"])
        ax.set_title(c["title"], fontsize=9)
        ax.grid(True, alpha=0.3)
        if c["series"]:
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(folder / c["file"], dpi=100)
        plt.close(fig)
        print(f"wrote {folder / c['file']}")


if __name__ == "__main__":
    main()
