#!/usr/bin/python3
"""Cost of shading and of analytic gradients against unshaded rendering (paper Sec. 3.2, Table 2).

Renders scenes/marschner_lobb_shaded.toml (standard scheme, step 0.25) unshaded and shaded, with
approximate and analytic gradients, `--repeats` times each, and reports the median GPU time and
MLS evaluations per second; also the RMSE between the approximate- and analytic-gradient images
(the paper's Figure 4). Writes out/bench/shading_cost.md and the two images side by side as
out/bench/figure4_approximate_vs_analytic.png (with ImageMagick's convert, when installed).
Usage: bench/shading_cost.py [--vmls build/src/app/vmls] [--size 512] [--repeats 3]
"""
import argparse
import json
import pathlib
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENE = ROOT / "scenes/marschner_lobb_shaded.toml"


def run(cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(map(str, cmd))}\n{r.stderr}")
    return r.stdout


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vmls", default=str(ROOT / "build/src/app/vmls"))
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--out", default=str(ROOT / "out/bench"))
    args = p.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    configs = [("unshaded, approximate gradient", "approximate", "false"),
               ("unshaded, analytic gradient", "analytic", "false"),
               ("shaded, approximate gradient", "approximate", "true"),
               ("shaded, analytic gradient", "analytic", "true")]
    rows = []
    for name, gradient, lit in configs:
        exr = out / f"shading_{gradient}_{'lit' if lit == 'true' else 'unlit'}.exr"
        runs = []
        for _ in range(args.repeats):
            print(f"{name} ...", flush=True)
            run([args.vmls, "render", SCENE, "-o", exr, "--set", f"reconstruction.gradient={gradient}",
                 "--set", f"lighting.enabled={lit}", "--set", f"camera.width={args.size}",
                 "--set", f"camera.height={args.size}"])
            runs.append(json.loads(exr.with_suffix(".json").read_text()))
        runs.sort(key=lambda r: r["render_ms"])
        r = runs[len(runs) // 2]
        rows.append((name, r, exr))
    base = rows[0][1]["render_ms"]
    lines = [f"# Cost of shading and analytic gradients ({args.size}x{args.size}, median of {args.repeats})", "",
             f"Device: {rows[0][1]['device']}. Scene: `scenes/marschner_lobb_shaded.toml` (standard scheme, "
             f"step 0.25). Command: `bench/shading_cost.py --size {args.size} --repeats {args.repeats}`.", "",
             "| configuration | MLS evaluations | GPU ms | evaluations / s | time vs unshaded approximate |",
             "|---|---|---|---|---|"]
    for name, r, _ in rows:
        lines.append(f"| {name} | {r['mls_evaluations']:,} | {r['render_ms']:.0f} | "
                     f"{r['evaluations_per_second'] / 1e6:.2f} M | {r['render_ms'] / base:.2f}x |")
    approx, analytic = rows[2][2], rows[3][2]
    cmp = run([args.vmls, "compare", approx, analytic, "--diff", out / "figure4_difference.png", "--gain", "4"])
    lines += ["", "Shaded, approximate vs analytic gradient (the paper's Figure 4), `vmls compare`:", "", "```",
              cmp.strip(), "```"]
    if shutil.which("convert"):
        subprocess.run(["convert", str(approx.with_suffix(".png")), str(analytic.with_suffix(".png")),
                        "+append", str(out / "figure4_approximate_vs_analytic.png")])
    text = "\n".join(lines) + "\n"
    (out / "shading_cost.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
