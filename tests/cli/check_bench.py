#!/usr/bin/env python3
"""Checks the outputs of `vmls bench --quick`: bench.csv has its columns and one row per
configuration, every error is finite, the RMSE of the standard scheme decreases as its step
shrinks (for every scene and reconstruction), table1.md and quality.csv exist.
Usage: check_bench.py DIR (standard library only)."""
import csv
import math
import pathlib
import sys

COLUMNS = ["scene", "grid", "dims", "reconstruction", "scheme", "step", "l_min", "l_max", "epsilon",
           "width", "height", "evaluations", "evaluations_per_ray", "fallbacks", "gpu_ms",
           "gpu_ms_min", "gpu_ms_max", "fps", "table_ms", "rmse", "max_abs", "rmse_analytic",
           "max_abs_analytic", "device"]


def main():
    out = pathlib.Path(sys.argv[1])
    with open(out / "bench.csv", newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            sys.exit(f"bench.csv lacks columns {missing}")
        rows = list(reader)
    if not rows:
        sys.exit("bench.csv has no rows")
    failures = []
    curves = {}
    for r in rows:
        for key in ("rmse", "max_abs", "gpu_ms"):
            v = float(r[key])
            if not math.isfinite(v) or v < 0:
                failures.append(f"{r['scene']} {r['reconstruction']} {r['scheme']}: {key} = {r[key]}")
        if int(r["evaluations"]) <= 0:
            failures.append(f"{r['scene']} {r['reconstruction']} {r['scheme']}: no evaluations")
        if r["scheme"] == "standard":
            curves.setdefault((r["scene"], r["reconstruction"]), []).append(
                (float(r["step"]), float(r["rmse"])))
    if not curves:
        failures.append("no standard-scheme rows")
    for (scene, rec), pts in sorted(curves.items()):
        pts.sort(reverse=True)  # largest step first
        print(f"{scene} {rec}: " + ", ".join(f"step {s:g} rmse {e:.3g}" for s, e in pts))
        if len(pts) < 3:
            failures.append(f"{scene} {rec}: only {len(pts)} standard steps")
        for (s0, e0), (s1, e1) in zip(pts, pts[1:]):
            if not e1 < e0:
                failures.append(f"{scene} {rec}: rmse {e1:.3g} at step {s1:g} is not below "
                                f"{e0:.3g} at step {s0:g}")
    for name in ("table1.md", "quality.csv", "quality.md"):
        if not (out / name).exists():
            failures.append(f"{name} missing")
    if failures:
        sys.exit("FAILED:\n  " + "\n  ".join(failures))
    print(f"bench outputs OK: {len(rows)} rows, {len(curves)} standard-scheme curves")


if __name__ == "__main__":
    main()
