#!/usr/bin/python3
"""The paper's reconstruction figures, rendered by vmls on the shaded Marschner-Lobb scene.

  figure3.png  Fig. 3: linear basis with support 1.8, 2.4, 4 (top row) and quadratic basis with
               support 2.6, 3, 4 (bottom row);
  figure7.png  Fig. 7: the analytic function, cubic B-spline convolution and linear MLS with
               support 2.4; plus trilinear interpolation and the interpolating weight of Eq. 8.
Each panel is titled with its RMSE against the analytic image and its GPU time. Writes the panels
and the montages to out/figures/ (needs python3-matplotlib).
Usage: bench/figures.py [--vmls build/src/app/vmls] [--size 384]
"""
import argparse
import json
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENE = ROOT / "scenes/marschner_lobb_shaded.toml"

FIGURE3 = [("linear, support 1.8", ["reconstruction.basis=linear", "reconstruction.support=1.8"]),
           ("linear, support 2.4", ["reconstruction.basis=linear", "reconstruction.support=2.4"]),
           ("linear, support 4", ["reconstruction.basis=linear", "reconstruction.support=4"]),
           ("quadratic, support 2.6", ["reconstruction.basis=quadratic", "reconstruction.support=2.6"]),
           ("quadratic, support 3", ["reconstruction.basis=quadratic", "reconstruction.support=3"]),
           ("quadratic, support 4", ["reconstruction.basis=quadratic", "reconstruction.support=4"])]
FIGURE7 = [("analytic", ["reconstruction.method=analytic"]),
           ("cubic B-spline", ["reconstruction.method=bspline"]),
           ("MLS linear, support 2.4", ["reconstruction.basis=linear", "reconstruction.support=2.4"]),
           ("trilinear", ["reconstruction.method=trilinear"]),
           ("MLS linear, interpolating weight, support 2.4",
            ["reconstruction.weight=interpolating", "reconstruction.support=2.4"]),
           ("MLS quadratic, support 3", ["reconstruction.basis=quadratic", "reconstruction.support=3"])]


def run(cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(map(str, cmd))}\n{r.stderr}")
    return r.stdout


def render(args, out, name, sets):
    exr = out / f"{name}.exr"
    cmd = [args.vmls, "render", SCENE, "-o", exr, "--set", f"camera.width={args.size}",
           "--set", f"camera.height={args.size}"]
    for s in sets:
        cmd += ["--set", s]
    print(f"{name} ...", flush=True)
    run(cmd)
    return exr, json.loads(exr.with_suffix(".json").read_text())


def rmse(args, a, b):
    return float(run([args.vmls, "compare", a, b]).split("\n")[0].split()[1])


def montage(path, title, panels, cols=3):
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 4.1 * rows), squeeze=False)
    for ax, (label, png) in zip(axes.flat, panels):
        ax.imshow(plt.imread(png))
        ax.set_title(label, fontsize=8)
        ax.axis("off")
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"wrote {path}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vmls", default=str(ROOT / "build/src/app/vmls"))
    p.add_argument("--size", type=int, default=384)
    p.add_argument("--out", default=str(ROOT / "out/figures"))
    args = p.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    truth, _ = render(args, out, "analytic", ["reconstruction.method=analytic"])
    for fig, configs, title in [
            ("figure3", FIGURE3, "Fig. 3: MLS basis and support on Marschner-Lobb 41^3"),
            ("figure7", FIGURE7, "Fig. 7: reconstructions of Marschner-Lobb 41^3")]:
        panels = []
        for label, sets in configs:
            name = label.replace(",", "").replace(" ", "_").lower()
            exr, stats = render(args, out, name, sets)
            e = rmse(args, exr, truth)
            panels.append((f"{label}\nRMSE {e:.3g} vs analytic, {stats['render_ms']:.0f} ms",
                           exr.with_suffix(".png")))
        montage(out / f"{fig}.png", f"{title} ({args.size}x{args.size}, {stats['device']})", panels)


if __name__ == "__main__":
    main()
