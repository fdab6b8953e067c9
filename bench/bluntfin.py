#!/usr/bin/python3
"""The paper's Figure 6 on the GPU: the NASA blunt fin (a 40x32x32 curvilinear PLOT3D grid) by the
piecewise-linear baseline (tet_linear), by MLS with isotropic balls and by MLS with ellipsoidal
supports (Eq. 7), side by side, and what the ellipsoids cost: MLS evaluations per second, octree
bytes and leaf lists, and the GPU bytes of the supports.

Renders scenes/bluntfin.toml with method = "tet_linear", scenes/bluntfin_balls.toml and
scenes/bluntfin.toml (--repeat times each; the median GPU time counts), reads `vmls info` of each,
and writes to --out (default bench/results/):
  bluntfin_figure6.png  the renders side by side, titled with their figures;
  bluntfin.md           the table of costs.
Usage: bench/bluntfin.py [--vmls build/src/app/vmls] [--size 512] [--repeat 3] [--out DIR]
(needs python3-matplotlib).
"""
import argparse
import json
import pathlib
import re
import statistics
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
CONFIGS = [("tet_linear", "piecewise linear in the tets", ROOT / "scenes/bluntfin.toml",
            ["reconstruction.method=tet_linear"]),
           ("balls", "MLS, isotropic balls", ROOT / "scenes/bluntfin_balls.toml", []),
           ("ellipsoids", "MLS, ellipsoids (Eq. 7)", ROOT / "scenes/bluntfin.toml", [])]


def run(cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(map(str, cmd))}\n{r.stderr}")
    return r.stdout


def info(args, scene, sets):
    text = run([args.vmls, "info", scene] + [a for s in sets for a in ("--set", s)])
    octree = re.search(r"octree: +depth (\d+), (\d+) nodes, (\d+) leaves, leaf list mean ([\d.]+) "
                       r"max (\d+), ([\d.]+) references per sample, (\d+) bytes, built in ([\d.]+) ms",
                       text)
    if not octree:
        sys.exit(f"unexpected vmls info output:\n{text}")
    samples = int(re.search(r"\): (\d+) vertices", text).group(1))
    return {"depth": int(octree.group(1)), "leaf_mean": float(octree.group(4)),
            "leaf_max": int(octree.group(5)), "refs_per_sample": float(octree.group(6)),
            "octree_bytes": int(octree.group(7)), "octree_ms": float(octree.group(8)),
            "samples": samples, "text": text}


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vmls", default=str(ROOT / "build/src/app/vmls"))
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--out", default=str(ROOT / "bench/results"))
    args = p.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    work = ROOT / "out/bluntfin"
    work.mkdir(parents=True, exist_ok=True)
    rows = []
    for key, label, scene, sets in CONFIGS:
        i = info(args, scene, sets)
        times, stats = [], None
        for r in range(args.repeat):
            exr = work / f"{key}.exr"
            print(f"{key}: render {r + 1}/{args.repeat} ...", flush=True)
            run([args.vmls, "render", scene, "-o", exr, "--set", f"camera.width={args.size}",
                 "--set", f"camera.height={args.size}"] + [a for s in sets for a in ("--set", s)])
            stats = json.loads(exr.with_suffix(".json").read_text())
            times.append(stats["render_ms"])
        ms = statistics.median(times)
        support_bytes = i["samples"] * (4 + (32 if key == "ellipsoids" else 0))
        rows.append({"key": key, "label": label, "ms": ms, "evals": stats["mls_evaluations"],
                     "eps": stats["mls_evaluations"] / (ms / 1000.0),
                     "fallbacks": stats["fallbacks"], "png": work / f"{key}.png",
                     "device": stats["device"], "support_bytes": support_bytes, **i})
    fig, axes = plt.subplots(1, len(rows), figsize=(6 * len(rows), 6.6))
    for ax, r in zip(axes, rows):
        ax.imshow(plt.imread(r["png"]))
        what = ("tet lookups" if r["key"] == "tet_linear" else
                f"MLS evaluations, {r['fallbacks']} fallbacks; octree {r['octree_bytes'] / 1e6:.1f} MB")
        ax.set_title(f"{r['label']}\n{r['ms']:.0f} ms, {r['eps'] / 1e6:.2f} M {what}", fontsize=9)
        ax.axis("off")
    fig.suptitle(f"Blunt fin, density, adaptive preintegration, k = 12 ({args.size}x{args.size}, "
                 f"{rows[0]['device']})", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    png = out / "bluntfin_figure6.png"
    fig.savefig(png, dpi=90)
    plt.close(fig)
    print(f"wrote {png}")
    lines = [f"# Blunt fin: ellipsoids vs balls ({args.size}x{args.size}, {rows[0]['device']})",
             "", f"Regenerate: `bench/bluntfin.py --size {args.size} --repeat {args.repeat}` "
             "(median GPU time of the repeats).", "",
             "| reconstruction | GPU ms | evaluations | M evaluations/s | fallbacks | octree bytes | "
             "depth | leaf list mean / max | references per sample | octree build ms | "
             "support bytes (GPU) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["key"] == "tet_linear":
            lines.append(f"| {r['label']} | {r['ms']:.0f} | {r['evals']} | {r['eps'] / 1e6:.2f} | "
                         "– | (octree over the tets) | | | | | |")
            continue
        lines.append(f"| {r['label']} | {r['ms']:.0f} | {r['evals']} | {r['eps'] / 1e6:.2f} | "
                     f"{r['fallbacks']} | {r['octree_bytes']} | {r['depth']} | "
                     f"{r['leaf_mean']:.1f} / {r['leaf_max']} | {r['refs_per_sample']:.1f} | "
                     f"{r['octree_ms']:.0f} | {r['support_bytes']} |")
    b, e = rows[1], rows[2]
    lines += ["", f"Ellipsoids over balls: {e['eps'] / b['eps']:.2f}x the evaluations per second, "
              f"{e['octree_bytes'] / b['octree_bytes']:.2f}x the octree bytes, "
              f"{e['ms'] / b['ms']:.2f}x the frame time.", ""]
    (out / "bluntfin.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
