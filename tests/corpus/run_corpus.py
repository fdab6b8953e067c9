#!/usr/bin/python3
"""The conversion corpus test: every file make_corpus.py wrote renders equal to its reference.

Usage: /usr/bin/python3 run_corpus.py VMLS SCENES CORPUS OUT [--limit RMSE]

For each group it renders the reference (a scene of the original file, or the group's first
conversion where there is no other original) and every conversion with the same scene: the
reference's scene with its [volume] table replaced by `file = "..."` alone (no source: the
extension decides), at 64 x 64 with 32^2 tables. It writes OUT/rmse.md (the table of RMSEs,
vmls compare's figures) and exits 1 when any conversion renders with an RMSE above the limit
(1e-6; 1e-4 for the conversions the manifest marks lossy: VTK's legacy ASCII writer keeps 6
digits of a float), is not finite, or fails to render.
"""

import json
import math
import os
import re
import subprocess
import sys
import tomllib

VMLS, SCENES, CORPUS, OUT = sys.argv[1:5]
LIMIT = float(sys.argv[sys.argv.index("--limit") + 1]) if "--limit" in sys.argv else 1e-6
SIZE = ["--set", "camera.width=64", "--set", "camera.height=64",
        "--set", "integration.table_size=32"]

# group: (scene of the settings, the reference: None = that scene's own file, else a corpus
# file; the point array)
GROUPS = {
    "grid": ("bucky.toml", None, "density"),
    "rectilinear": ("bucky.toml", "rectilinear/bucky_legacy51_ascii.vtk", "density"),
    "hexahedra": ("bucky.toml", "hexahedra/bucky_hex_legacy51_ascii.vtk", "density"),
    "curvilinear": ("bluntfin.toml", None, "density"),
    "tets": ("torso.toml", None, "voltage"),
    "points": ("torso.toml", "points/torso_points.xyzf", "voltage"),
}


def scene_for(base, data_file, array):
    """The base scene's text with [volume] holding only the file, the array and its range."""
    text = open(os.path.join(SCENES, base)).read()
    volume = tomllib.loads(text).get("volume", {})
    lines, out, skipping = text.splitlines(), [], False
    for line in lines:
        if re.match(r"^\s*\[", line):
            skipping = line.strip() == "[volume]"
            if skipping:
                out.append("[volume]")
                out.append(f"file = {json.dumps(os.path.abspath(data_file))}")
                if not data_file.endswith(".xyzf"):
                    out.append(f"array = {json.dumps(array)}")
                if "range" in volume:
                    out.append(f"range = {json.dumps(volume['range'])}")
                continue
        if not skipping:
            out.append(line)
    return "\n".join(out) + "\n"


def render(scene, image):
    run = subprocess.run([VMLS, "render", scene, "-o", image] + SIZE, capture_output=True,
                         text=True)
    return run.returncode == 0, (run.stdout + run.stderr).strip().splitlines()


def compare(a, b):
    run = subprocess.run([VMLS, "compare", a, b], capture_output=True, text=True)
    figures = dict(line.split(" ", 1) for line in run.stdout.splitlines() if " " in line)
    try:
        return float(figures["rmse"]), float(figures["max_abs"])
    except (KeyError, ValueError):
        return math.nan, math.nan


os.makedirs(os.path.join(OUT, "scenes"), exist_ok=True)
manifest = json.load(open(os.path.join(CORPUS, "manifest.json")))
rows, failures = [], []
for group, (base, reference, array) in GROUPS.items():
    ref_image = os.path.join(OUT, f"{group}_reference.exr")
    if reference is None:
        ref_scene = os.path.join(SCENES, base)
        ref_name = f"scenes/{base}"
    else:
        ref_scene = os.path.join(OUT, "scenes", f"{group}_reference.toml")
        open(ref_scene, "w").write(scene_for(base, os.path.join(CORPUS, reference), array))
        ref_name = reference
    ok, log = render(ref_scene, ref_image)
    if not ok:
        failures.append(f"{group}: the reference {ref_name} did not render: {log[-1:]}")
        continue
    print(f"{group}: reference {ref_name}: {log[-1] if log else ''}", flush=True)
    for entry in (e for e in manifest if e["group"] == group):
        if entry["file"] == reference:
            continue
        stem = os.path.splitext(os.path.basename(entry["file"]))[0]
        scene = os.path.join(OUT, "scenes", f"{group}_{stem}.toml")
        open(scene, "w").write(scene_for(base, os.path.join(CORPUS, entry["file"]), array))
        image = os.path.join(OUT, f"{group}_{stem}.exr")
        ok, log = render(scene, image)
        rmse, max_abs = compare(ref_image, image) if ok else (math.nan, math.nan)
        limit = LIMIT if entry["lossless"] else 1e-4
        passed = ok and rmse <= limit  # NaN fails
        rows.append((entry, ref_name, rmse, max_abs, passed))
        status = "ok" if passed else "FAIL"
        print(f"  {status} {entry['file']}: rmse {rmse:.3g}, max {max_abs:.3g}", flush=True)
        if not passed:
            failures.append(f"{entry['file']}: rmse {rmse} (limit {limit}); "
                            f"{' / '.join(log[-2:])}")

with open(os.path.join(OUT, "rmse.md"), "w") as f:
    f.write("| file | format | encoding | compressor | header | byte order | lossless | reference "
            "| RMSE | max abs |\n|---|---|---|---|---|---|---|---|---|---|\n")
    for e, ref, rmse, max_abs, passed in rows:
        f.write(f"| {os.path.basename(e['file'])} | {e['format']} | {e['encoding']} | "
                f"{e['compressor']} | {e['header']} | {e['byte_order']} | "
                f"{'yes' if e['lossless'] else 'no (6 digits)'} | {ref} | {rmse:.3g} | "
                f"{max_abs:.3g} |\n")
lossy = sum(not r[0]["lossless"] for r in rows)
print(f"run_corpus: {len(rows)} conversions ({lossy} lossy), {len(rows) - sum(r[4] for r in rows)}"
      f" over their limit; largest RMSE of the lossless ones "
      f"{max((r[2] for r in rows if r[0]['lossless']), default=math.nan):.3g}; table in "
      f"{os.path.join(OUT, 'rmse.md')}")
for line in failures:
    print("FAIL " + line)
sys.exit(1 if failures or not rows else 0)
