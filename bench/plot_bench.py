#!/usr/bin/python3
"""Charts of a `vmls bench` run (vmls bench calls this; it can also be rerun by hand).

Reads DIR/bench.csv and DIR/quality.csv and writes
  DIR/rmse_vs_time.png         RMSE against GPU time per frame, one panel per data set (and one
                               against the analytic truth where there is one), a curve per
                               reconstruction and scheme, the Pareto front in black;
  DIR/rmse_vs_evaluations.png  the same against evaluations per frame;
  DIR/quality.png              reconstruction quality on Marschner-Lobb against the support.
Usage: bench/plot_bench.py DIR        (needs matplotlib: apt-get install python3-matplotlib)
"""
import csv
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def value(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else math.nan


def pareto(points):
    """The points no other point beats in both cost and error (lower is better)."""
    front, best = [], math.inf
    for x, y in sorted(points):
        if y < best:
            front.append((x, y))
            best = y
    return front


def panels(rows):
    """(title, scene, error column) for each panel: each scene against its own truths, and
    against the analytic truth where the scene has one."""
    out = []
    for scene in dict.fromkeys(r["scene"] for r in rows):
        out.append((f"{scene}: vs each reconstruction's own truth (integration error)", scene,
                    "rmse"))
        if any(r["scene"] == scene and r["reconstruction"] == "analytic" for r in rows):
            out.append((f"{scene}: vs analytic truth (reconstruction + integration)", scene,
                        "rmse_analytic"))
    return out


def speed_accuracy(rows, cost, xlabel, path):
    ps = panels(rows)
    cols = min(3, len(ps))
    nrows = (len(ps) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(5.2 * cols, 4.2 * nrows), squeeze=False)
    device = rows[0]["device"] if rows else "?"
    for ax, (title, scene, err) in zip(axes.flat, ps):
        all_points = []
        curves = {}
        for r in rows:
            if r["scene"] != scene or r["scheme"] not in ("standard", "adaptive"):
                continue
            x, y = value(r, cost), value(r, err)
            if not (x > 0 and y > 0):
                continue
            # The adaptive scheme per subdivision (rows before the column: the paper's).
            scheme = r["scheme"]
            if scheme == "adaptive":
                scheme = f"adaptive {r.get('subdivision') or 'bisection'}"
            curves.setdefault((r["reconstruction"], scheme), []).append((x, y, r))
            all_points.append((x, y))
        recs = sorted({rec for rec, _ in curves})
        colors = {rec: f"C{i}" for i, rec in enumerate(recs)}
        for (rec, scheme), pts in sorted(curves.items()):
            # The standard scheme as a curve over its steps (in step order), adaptive dashed
            # (bisection) or dotted (predicted).
            if scheme == "standard":
                pts.sort(key=lambda p: -float(p[2]["step"]))
            else:
                pts.sort(key=lambda p: float(p[2]["epsilon"]))
            style = {"standard": "-o", "adaptive predicted": ":^"}.get(scheme, "--s")
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, ms=4, color=colors[rec],
                    label=f"{rec} {scheme}")
        front = pareto(all_points)
        if front:
            ax.step([p[0] for p in front], [p[1] for p in front], "k-", where="post", lw=1.0,
                    alpha=0.6)
            ax.plot([p[0] for p in front], [p[1] for p in front], "ko", mfc="none", ms=9,
                    label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("RMSE (premultiplied RGB)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6)
    for ax in list(axes.flat)[len(ps):]:
        ax.axis("off")
    size = rows[0]["width"] if rows else "?"
    fig.suptitle(f"Speed against accuracy, {size}x{size} images, {device}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def quality(rows, path):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    groups = {}
    for r in rows:
        if r["method"] == "mls":
            groups.setdefault(f"mls {r['basis']} {r['weight']}", []).append(r)
    for name, rs in sorted(groups.items()):
        rs.sort(key=lambda r: value(r, "support"))
        xs = [value(r, "support") for r in rs]
        style = "-o" if "wendland" in name else "--^"
        a.plot(xs, [value(r, "rms_value_error") for r in rs], style, ms=4, label=name)
        b.plot(xs, [value(r, "mean_gradient_angle_deg") for r in rs], style, ms=4, label=name)
    for r in rows:
        if r["method"] != "mls":
            a.axhline(value(r, "rms_value_error"), ls=":", color="k" if r["method"] == "bspline" else "gray",
                      label=r["method"])
            b.axhline(value(r, "mean_gradient_angle_deg"), ls=":",
                      color="k" if r["method"] == "bspline" else "gray", label=r["method"])
    points = rows[0]["points"] if rows else "?"
    a.set_title(f"RMS value error, {points} random points", fontsize=9)
    b.set_title("Mean gradient angle error (degrees)", fontsize=9)
    for ax in (a, b):
        ax.set_xlabel("MLS support (grid spacings)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6)
    fig.suptitle("Reconstruction quality on Marschner-Lobb 41^3 against the analytic function",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    if (out / "bench.csv").exists():
        rows = read(out / "bench.csv")
        speed_accuracy(rows, "gpu_ms", "GPU time per frame (ms)", out / "rmse_vs_time.png")
        speed_accuracy(rows, "evaluations", "evaluations per frame", out / "rmse_vs_evaluations.png")
    if (out / "quality.csv").exists():
        quality(read(out / "quality.csv"), out / "quality.png")


if __name__ == "__main__":
    main()
