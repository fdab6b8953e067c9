#!/usr/bin/python3
"""Adaptive vs standard preintegration, matched by accuracy (the paper's Table 1, done fairly).

For each scene: a ground-truth render (the same reconstruction integrated with truth_step), the
adaptive scheme at the paper's parameters, and the standard scheme over a sweep of steps. RMSE is
measured with `vmls compare` against the truth. The headline: the largest standard step whose RMSE
is at most the adaptive scheme's, and the evaluation and GPU-time ratios at that point.

Writes out/bench/adaptive_vs_standard.{csv,md} (and .png when matplotlib is available) and prints
the table. Usage: bench/adaptive_vs_standard.py [--vmls build/src/app/vmls] [--size 256] [--repeats 3]
"""
import argparse
import csv
import json
import math
import pathlib
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENES = [
    # name, scene file, the paper's adaptive parameters (Table 1: l_min, l_max, epsilon)
    ("marschner_lobb", "scenes/marschner_lobb.toml", (0.16, 2.6, 0.03)),
    ("bucky", "scenes/bucky.toml", (0.25, 4.0, 0.03)),
]
STEPS = [2.0, 1.5, 1.0, 0.75, 0.5, 0.35, 0.25, 0.18, 0.125, 0.09]


def run(cmd):
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"failed: {' '.join(map(str, cmd))}\n{result.stderr}")
    return result.stdout


def render(args, scene, out, sets, truth=False):
    """Renders `repeats` times (once for truth); returns the stats of the median GPU time."""
    cmd = [args.vmls, "render", ROOT / scene, "-o", out]
    for s in sets + [f"camera.width={args.size}", f"camera.height={args.size}"]:
        cmd += ["--set", s]
    if truth:
        cmd.append("--truth")
    runs = []
    for _ in range(1 if truth else args.repeats):
        run(cmd)
        runs.append(json.loads(pathlib.Path(out).with_suffix(".json").read_text()))
    runs.sort(key=lambda r: r["render_ms"])
    return runs[len(runs) // 2]


def rmse(args, a, b):
    out = run([args.vmls, "compare", a, b])
    return float(out.split("\n")[0].split()[1])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vmls", default=str(ROOT / "build/src/app/vmls"))
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--out", default=str(ROOT / "out/bench"))
    args = p.parse_args()
    outdir = pathlib.Path(args.out)
    outdir.mkdir(parents=True, exist_ok=True)

    rows, headlines = [], []
    for name, scene, (lmin, lmax, eps) in SCENES:
        print(f"{name}: ground truth ...", flush=True)
        truth_exr = outdir / f"{name}_truth.exr"
        truth = render(args, scene, truth_exr, [], truth=True)
        rows.append(dict(scene=name, scheme="truth", parameters=f"step {truth['step']}",
                         evaluations=truth["mls_evaluations"], render_ms=truth["render_ms"], rmse=0.0))
        print(f"{name}: adaptive ...", flush=True)
        exr = outdir / f"{name}_adaptive.exr"
        a = render(args, scene, exr, ["integration.scheme=adaptive", f"integration.l_min={lmin}",
                                      f"integration.l_max={lmax}", f"integration.epsilon={eps}"])
        a_rmse = rmse(args, exr, truth_exr)
        rows.append(dict(scene=name, scheme="adaptive", parameters=f"l_min {lmin}, l_max {lmax}, eps {eps}",
                         evaluations=a["mls_evaluations"], render_ms=a["render_ms"], rmse=a_rmse))
        standard = []
        for step in STEPS:
            print(f"{name}: standard step {step} ...", flush=True)
            exr = outdir / f"{name}_standard_{step}.exr"
            s = render(args, scene, exr, ["integration.scheme=standard", f"integration.step={step}"])
            e = rmse(args, exr, truth_exr)
            standard.append((step, s, e))
            rows.append(dict(scene=name, scheme="standard", parameters=f"step {step}",
                             evaluations=s["mls_evaluations"], render_ms=s["render_ms"], rmse=e))
        # The cheapest standard step at least as accurate as adaptive.
        matched = [x for x in standard if x[2] <= a_rmse]
        if matched:
            step, s, e = max(matched, key=lambda x: x[0])
            headlines.append(dict(scene=name, adaptive_rmse=a_rmse, adaptive_evals=a["mls_evaluations"],
                                  adaptive_ms=a["render_ms"], step=step, standard_rmse=e,
                                  standard_evals=s["mls_evaluations"], standard_ms=s["render_ms"],
                                  device=a["device"]))
        else:
            headlines.append(dict(scene=name, adaptive_rmse=a_rmse, step=None, device=a["device"]))

    with open(outdir / "adaptive_vs_standard.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    lines = [f"# Adaptive vs standard preintegration, matched by RMSE ({args.size}x{args.size}, "
             f"median of {args.repeats} GPU times)", "",
             f"Device: {headlines[0]['device']}. Command: `bench/adaptive_vs_standard.py --size {args.size} "
             f"--repeats {args.repeats}`. RMSE over premultiplied RGB against the truth render "
             "(`vmls compare`).", "",
             "| scene | adaptive RMSE | standard step with RMSE <= it | its RMSE | evaluations std / adaptive | "
             "GPU ms std / adaptive | evaluation ratio | time ratio |", "|---|---|---|---|---|---|---|---|"]
    for h in headlines:
        if h["step"] is None:
            lines.append(f"| {h['scene']} | {h['adaptive_rmse']:.4f} | none in the sweep | | | | | |")
            continue
        lines.append(f"| {h['scene']} | {h['adaptive_rmse']:.4f} | {h['step']} | {h['standard_rmse']:.4f} | "
                     f"{h['standard_evals']:,} / {h['adaptive_evals']:,} | {h['standard_ms']:.0f} / {h['adaptive_ms']:.0f} | "
                     f"{h['standard_evals'] / h['adaptive_evals']:.2f}x | {h['standard_ms'] / h['adaptive_ms']:.2f}x |")
    lines += ["", "| scene | scheme | parameters | MLS evaluations | GPU ms | RMSE vs truth |", "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['scheme']} | {r['parameters']} | {r['evaluations']:,} | "
                     f"{r['render_ms']:.0f} | {r['rmse']:.4f} |")
    text = "\n".join(lines) + "\n"
    (outdir / "adaptive_vs_standard.md").write_text(text)
    print(text)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not available: no chart")
        return
    fig, axes = plt.subplots(1, len(SCENES), figsize=(6 * len(SCENES), 4.5))
    for ax, (name, _, _) in zip(axes, SCENES):
        std = [r for r in rows if r["scene"] == name and r["scheme"] == "standard"]
        ad = [r for r in rows if r["scene"] == name and r["scheme"] == "adaptive"]
        ax.loglog([r["render_ms"] for r in std], [r["rmse"] for r in std], "o-", label="standard (step sweep)")
        for r in std:
            ax.annotate(r["parameters"].split()[1], (r["render_ms"], r["rmse"]), fontsize=7)
        ax.loglog([r["render_ms"] for r in ad], [r["rmse"] for r in ad], "r*", markersize=14,
                  label="adaptive (paper's parameters)")
        ax.set_xlabel("GPU time per frame (ms)")
        ax.set_ylabel("RMSE vs ground truth")
        ax.set_title(name)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle(f"RMSE vs time, {args.size}x{args.size}, {headlines[0]['device']}")
    fig.tight_layout()
    fig.savefig(outdir / "adaptive_vs_standard.png", dpi=110)
    print(f"chart: {outdir / 'adaptive_vs_standard.png'}")


if __name__ == "__main__":
    main()
