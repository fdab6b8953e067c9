#!/usr/bin/env python3
"""Per-rank memory and compositing of data-parallel renders for N ranks, against the model of
docs/distributed.md.

Usage: bench/distributed_scaling.py [--vmls build/src/app/vmls] [--ranks 1,2,4,8]
           [--scene scenes/bucky_tets.toml] [--size 128] [--out bench/results/distributed_scaling.md]

Runs `mpiexec -n N --oversubscribe --bind-to none vmls render SCENE` for each N (lavapipe is a
CPU device: binding a rank to one core, Open MPI's default for N <= 2, would starve its threads)
and reads rank 0's stats JSON: samples and ghosts held, the volume's device bytes (samples and
octree) and all device bytes per rank, the slowest render and the compositing time.
"""
import argparse
import json
import os
import subprocess
import sys
import time

ap = argparse.ArgumentParser()
ap.add_argument("--vmls", default="build/src/app/vmls")
ap.add_argument("--ranks", default="1,2,4,8")
ap.add_argument("--scene", default="scenes/bucky_tets.toml")
ap.add_argument("--size", type=int, default=128)
ap.add_argument("--mpiexec", default="mpiexec")
ap.add_argument("--out", default="bench/results/distributed_scaling.md")
a = ap.parse_args()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_btl_vader_single_copy_mechanism="none")
rows = []
for n in [int(x) for x in a.ranks.split(",")]:
    exr = f"out/distributed_scaling/n{n}.exr"
    cmd = [a.mpiexec, "-n", str(n), "--oversubscribe", "--bind-to", "none", a.vmls, "render",
           a.scene, "--set", f"camera.width={a.size}", "--set", f"camera.height={a.size}", "-o", exr]
    print(" ".join(cmd), flush=True)
    t0 = time.time()
    r = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.time() - t0
    if r.returncode != 0:
        sys.exit(f"N = {n} failed: {r.stderr[-1000:]}")
    stats = json.load(open(exr.replace(".exr", ".json")))
    d = stats["distributed"]
    ranks = [d[f"rank_{i}"] for i in range(n)]
    rows.append(dict(n=n, wall=wall, stats=stats, ranks=ranks))

one = rows[0]
s1 = max(r["samples"] for r in one["ranks"]) * (1 if one["n"] == 1 else one["n"])
mib = 2.0 ** 20
one_vol = max(r["volume_bytes"] for r in one["ranks"]) / mib
pixels = one["stats"]["width"] * one["stats"]["height"]
lines = [f"# Data-parallel scaling: {os.path.basename(a.scene)}, {a.size}x{a.size}",
         "",
         f"`{' '.join(sys.argv)}` on {one['stats']['device']}, 2 cores; ranks oversubscribed, so",
         "times show work and exchange, not speedup. Per rank: the most over the ranks. Model:",
         "samples S/N + ghosts, volume bytes those of one process x samples held / S (the rest of\n"
         "the device bytes is per rank: tables, ray states). A mesh is read by rank 0, which sends every\n"
         "other rank its brick and the hull's triangles reaching it: only rank 0's host memory holds\n"
         "the whole. Compositing (direct send) sends and receives (N-1)/N x P x 16 B",
         "per rank and P x 16 / N B to rank 0 (P pixels).",
         "",
         "| N | samples / rank | ghosts / rank | S/N | hull triangles / rank | volume MiB / rank | volume MiB model | device MiB / rank | "
         "host MiB rank 0 | host MiB other ranks | render ms (slowest) | composite ms | exchange KiB / rank | evaluations | "
         "wall s |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
for row in rows:
    n, rk = row["n"], row["ranks"]
    samples = max(r["samples"] for r in rk)
    ghosts = max(r["ghost_samples"] for r in rk)
    model = s1 / n
    # Volume bytes scale with the samples held (the octree's references per sample stay).
    vmodel = one_vol * samples / s1
    vol = max(r["volume_bytes"] for r in rk) / mib
    dev = max(r["device_bytes"] for r in rk) / mib
    # Rank 0 reads files that cannot be read in parts (meshes) and sends the others their bricks.
    host = rk[0]["host_peak_bytes"] / mib
    others = f'{max(r["host_peak_bytes"] for r in rk[1:]) / mib:.0f}' if n > 1 else "-"
    render = max(r["render_ms"] for r in rk)
    comp = max(r["composite_ms"] for r in rk)
    exch = 2 * (n - 1) / n * pixels * 16 / 1024
    hull = max(r.get("hull_triangles", 0) for r in rk)
    lines.append(f"| {n} | {samples} | {ghosts} | {model:.0f} | {hull} | {vol:.1f} | {vmodel:.1f} | {dev:.1f} | {host:.0f} | {others} | "
                 f"{render:.0f} | {comp:.1f} | {exch:.0f} | {row['stats']['mls_evaluations']} | "
                 f"{row['wall']:.1f} |")
os.makedirs(os.path.dirname(a.out), exist_ok=True)
open(a.out, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
print(f"wrote {a.out}")
