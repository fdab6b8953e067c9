#!/usr/bin/python3
"""How the data size matters for irregular data (the paper: neighbour search is O(log n)).

The bucky ball tetrahedralized by TetGen at about 10K, 100K and 1.2M tets (`vmls mesh box`), each
rendered with scenes/bucky_tets.toml at --size (default 512) on the GPU, --repeats times. Reports
per mesh: vertices, tets, the octree's build time, depth, leaf lists and bytes (from `vmls info`),
the hull's boundary faces and BVH bytes, the median GPU frame time and evaluations per second.
Writes out/bench/irregular_scaling.md. Usage: bench/irregular_scaling.py [--size 512] [--repeats 3]
"""
import argparse
import json
import pathlib
import re
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENE = ROOT / "scenes/bucky_tets.toml"


def run(cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(map(str, cmd))}\n{r.stderr}")
    return r.stdout


def field(pattern, text):
    m = re.search(pattern, text)
    if not m:
        sys.exit(f"'{pattern}' not in:\n{text}")
    return m.group(1)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vmls", default=str(ROOT / "build/src/app/vmls"))
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--out", default=str(ROOT / "out/bench"))
    args = p.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for target in (10000, 100000, 1200000):
        base = out / f"bucky_{target}"
        print(f"mesh of ~{target} tets ...", flush=True)
        run([args.vmls, "mesh", "box", ROOT / "scenes/bucky.toml", "--tets", target, "-o", base])
        sets = ["--set", f"volume.file=\"{base}.node\"", "--set", f"camera.width={args.size}",
                "--set", f"camera.height={args.size}"]
        info = run([args.vmls, "info", SCENE] + sets)
        print(info, flush=True)
        exr = out / f"bucky_{target}.exr"
        runs = []
        for _ in range(args.repeats):
            run([args.vmls, "render", SCENE, "-o", exr] + sets)
            runs.append(json.loads(exr.with_suffix(".json").read_text()))
        ms = statistics.median(r["render_ms"] for r in runs)
        r = runs[0]
        rows.append(dict(
            tets=int(field(r"(\d+) tets", info)), vertices=int(field(r"(\d+) vertices", info)),
            octree_ms=float(field(r"built in ([0-9.e+-]+) ms", info)),
            depth=int(field(r"depth (\d+)", info)),
            leaf_mean=float(field(r"leaf list mean ([0-9.e+-]+)", info)),
            leaf_max=int(field(r"leaf list mean [0-9.e+-]+ max (\d+)", info)),
            refs=float(field(r"([0-9.e+-]+) references per sample", info)),
            octree_bytes=int(field(r"references per sample, (\d+) bytes", info)),
            faces=int(field(r"(\d+) boundary faces", info)),
            hull_bytes=int(field(r"nodes, (\d+) bytes", info)),
            hull_ms=float(field(r"hull: .* built in ([0-9.e+-]+) ms", info)),
            ms=ms, evals=r["mls_evaluations"], device=r["device"]))
    lines = [f"# Irregular data: the bucky ball tet mesh at three sizes ({args.size}x{args.size})", "",
             f"Device: {rows[0]['device']}. Scene `scenes/bucky_tets.toml` (linear MLS, h_i = 1.2 x "
             "distance to the 12th nearest vertex, adaptive scheme, two shaded isosurfaces), "
             f"median GPU time of {args.repeats} renders (hull pass included). Command: "
             f"`bench/irregular_scaling.py --size {args.size} --repeats {args.repeats}`.", "",
             "| tets | vertices | octree build ms | depth | leaf list mean / max | refs per sample "
             "| octree MB | boundary faces | hull BVH MB, build ms | frame ms | evaluations | "
             "evaluations / s |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['tets']} | {r['vertices']} | {r['octree_ms']:.0f} | {r['depth']} | "
                     f"{r['leaf_mean']:.1f} / {r['leaf_max']} | {r['refs']:.1f} | "
                     f"{r['octree_bytes'] / 1e6:.2f} | {r['faces']} | {r['hull_bytes'] / 1e6:.2f}, "
                     f"{r['hull_ms']:.0f} | {r['ms']:.0f} | {r['evals']} | "
                     f"{r['evals'] / (r['ms'] * 1e-3) / 1e6:.2f} M |")
    text = "\n".join(lines) + "\n"
    (out / "irregular_scaling.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
