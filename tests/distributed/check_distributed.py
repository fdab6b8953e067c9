#!/usr/bin/env python3
"""Renders under mpiexec with 1-4 ranks and compares each image with one process.

Usage: check_distributed.py VMLS MPIEXEC SCENES OUT

Every render runs with the Vulkan validation layer (--validate: any message fails it). Early ray
termination keeps its default (opacity_cutoff = 0.99): a ray that reaches the cutoff inside a
brick behind another is cast again from the colour in front of it, so it stops where one
process's does. Exits non-zero with the failed checks listed.
"""
import json
import os
import re
import subprocess
import sys

vmls, mpiexec, scenes, out = sys.argv[1:5]
os.makedirs(out, exist_ok=True)
failures = []
SMALL = ["--set", "camera.width=64", "--set", "camera.height=64"]
EXACT = ["--set", "integration.scheme=standard"]


def run(cmd, expect_ok=True):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if expect_ok and r.returncode != 0:
        failures.append(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()[-800:]}")
    return r


def render(scene, name, ranks, extra=(), truth=False):
    path = os.path.join(out, name + ".exr")
    cmd = [vmls, "render", os.path.join(scenes, scene), "-o", path, "--validate", *SMALL, *extra]
    if truth:
        cmd.append("--truth")
    if ranks > 0:
        cmd = [mpiexec, "-n", str(ranks), "--oversubscribe", "--bind-to", "none", *cmd]
    run(cmd)
    return path


def compare(a, b):
    r = run([vmls, "compare", a, b])
    values = dict(re.findall(r"^(\w+) ([-+0-9.eE]+|nan)$", r.stdout, re.M))
    return float(values.get("rmse", "nan")), float(values.get("max_abs", "nan"))


def check(label, value, ok):
    # A NaN fails every comparison.
    passed = value == value and ok(value)
    print(f"{'ok  ' if passed else 'FAIL'} {label}: {value:.3g}")
    if not passed:
        failures.append(f"{label}: {value}")


# 1. The standard scheme on N = 1..4 ranks equals one process (a grid, a mesh, a nonconvex mesh;
#    shading on).
#    The grids' ranks read only their brick's samples (a raw file row by row: bucky).
cases = [("marschner_lobb.toml", "ml", []),
         ("bucky.toml", "bucky", []),
         ("marschner_lobb_shaded.toml", "mls", []),
         ("torso.toml", "torso", ["--set", "lighting.enabled=true"]),
         ("torus_tets.toml", "torus", ["--set", "lighting.enabled=true"])]
for scene, name, extra in cases:
    one = render(scene, f"{name}_one", 0, EXACT + extra)
    for n in (1, 2, 3, 4):
        img = render(scene, f"{name}_n{n}", n, EXACT + extra)
        check(f"{name} standard, {n} ranks against one process, RMSE", compare(one, img)[0],
              lambda v: v <= 1e-5)

#    A grid in a format read whole (legacy VTK structured points): rank 0 reads it and sends
#    each rank its brick.
iron = EXACT + ["--set", "volume.source=mesh", "--set", "volume.range=[0,255]", "--set",
                "volume.file=" + os.path.join(os.path.dirname(scenes), "..", "shared", "data",
                                              "iron_protein_68", "ironProt.vtk")]
one = render("marschner_lobb.toml", "iron_one", 0, iron)
img = render("marschner_lobb.toml", "iron_n3", 3, iron)
check("iron protein (.vtk grid, read by rank 0), 3 ranks against one process, RMSE",
      compare(one, img)[0], lambda v: v <= 1e-5)

#    method = "tet_linear": each rank holds the tets reaching its brick, with the whole mesh's
#    vertex gradients at their vertices.
linear = EXACT + ["--set", "lighting.enabled=true", "--set", "reconstruction.method=tet_linear"]
one = render("torso.toml", "torso_linear_one", 0, linear)
img = render("torso.toml", "torso_linear_n3", 3, linear)
check("torso tet_linear, 3 ranks against one process, RMSE", compare(one, img)[0],
      lambda v: v <= 1e-5)

# 2. The adaptive scheme (predicted subdivision, the default) against the truth: as close as one
#    process is.
truth = render("marschner_lobb.toml", "ml_truth", 0, truth=True)
base = compare(render("marschner_lobb.toml", "ml_adaptive_one", 0), truth)[0]
for n in (2, 4):
    img = render("marschner_lobb.toml", f"ml_adaptive_n{n}", n)
    check(f"ml adaptive, {n} ranks, RMSE against --truth (one process {base:.4g})",
          compare(img, truth)[0], lambda v: v <= 1.1 * base + 1e-4)

# 3. Image-parallel equals one process exactly.
one = render("torso.toml", "torso_default_one", 0)
for n in (2, 3):
    img = render("torso.toml", f"torso_image_n{n}", n, ["--distribute", "image"])
    check(f"torso image-parallel, {n} ranks against one process, RMSE", compare(one, img)[0],
          lambda v: v <= 1e-6)

# 4. Early termination: the continued rays are what makes the default cutoff exact; without
#    early termination (cutoff 1) the images are equal too, and no ray is cast again.
img = render("marschner_lobb.toml", "ml_nocutoff_n3", 3,
             EXACT + ["--set", "integration.opacity_cutoff=1"])
one = render("marschner_lobb.toml", "ml_nocutoff_one", 0,
             EXACT + ["--set", "integration.opacity_cutoff=1"])
check("ml standard with cutoff 1, 3 ranks against one process, RMSE", compare(one, img)[0],
      lambda v: v <= 1e-5)
continued = [json.load(open(os.path.join(out, f"ml_n{n}.json")))["distributed"]["totals"]
             ["continued_rays"] for n in (2, 3, 4)]
none = json.load(open(os.path.join(out, "ml_nocutoff_n3.json")))["distributed"]["totals"]
check(f"ml rays continued at cutoff 0.99 on 2-4 ranks {continued} (some must be)",
      float(min(continued)), lambda v: v > 0)
check("ml rays continued at cutoff 1, 3 ranks", float(none["continued_rays"]), lambda v: v == 0)

# 5. Negative control: without ghosts the bricks' faces show (seams).
one = os.path.join(out, "ml_one.exr")
img = render("marschner_lobb.toml", "ml_noghosts_n4", 4, EXACT + ["--no-ghosts"])
check("ml without ghosts, 4 ranks, RMSE (must show seams)", compare(one, img)[0],
      lambda v: v > 1e-3)

# 6. MPI_Reduce_scatter_block with the non-commutative "over" (open-mpi/ompi#8010: Open MPI 4.1
#    must keep the operand order) equals the direct-send compositing.
direct = os.path.join(out, "ml_n4.exr")
img = render("marschner_lobb.toml", "ml_reduce_scatter_n4", 4,
             EXACT + ["--compositing", "reduce_scatter"])
check("ml reduce_scatter compositing against direct send, 4 ranks, RMSE", compare(direct, img)[0],
      lambda v: v <= 1e-6)

# 7. A view from inside the domain.
inside = EXACT + ["--set", "camera.eye=[0.3,-0.5,0.2]", "--set", "camera.target=[0,0,0]"]
one = render("marschner_lobb.toml", "ml_inside_one", 0, inside)
img = render("marschner_lobb.toml", "ml_inside_n4", 4, inside)
check("ml from inside the domain, 4 ranks against one process, RMSE", compare(one, img)[0],
      lambda v: v <= 1e-5)

#    And from inside the torus's tube: each rank holds only the hull's triangles reaching its
#    brick, and the depth at a ray's entry into a brick comes from the other ranks' crossings
#    (here 1 at the eye).
inside = EXACT + ["--set", "lighting.enabled=true", "--set", "camera.eye=[1.0,-0.1,0.05]",
                  "--set", "camera.target=[0.6,0.9,0.0]"]
one = render("torus_tets.toml", "torus_inside_one", 0, inside)
for n in (2, 4):
    img = render("torus_tets.toml", f"torus_inside_n{n}", n, inside)
    check(f"torus from inside its tube, {n} ranks against one process, RMSE",
          compare(one, img)[0], lambda v: v <= 1e-5)
check("torus from inside its tube differs from the view outside (the case is live), RMSE",
      compare(one, os.path.join(out, "torus_n1.exr"))[0], lambda v: v > 1e-2)

#    A rank's brick past one binding (lowered here to a third of what a rank's octree needs)
#    renders as sub-bricks on its device, each continuing the rays of the ones in front.
split = EXACT + ["--set", "lighting.enabled=true", "--brick-texels", "500000"]
one = os.path.join(out, "torso_one.exr")
img = render("torso.toml", "torso_split_n2", 2, split)
check("torso, 2 ranks in sub-bricks of 500000 texels, against one process, RMSE",
      compare(one, img)[0], lambda v: v <= 1e-5)
per = [json.load(open(os.path.join(out, "torso_split_n2.json")))["distributed"][f"rank_{r}"]
       ["bricks"] for r in range(2)]
check(f"torso sub-bricks per rank {per}, fewest", float(min(per)), lambda v: v >= 2)
#    The same with method = "tet_linear": the sub-bricks split the rank's tets.
one = os.path.join(out, "torso_linear_one.exr")
img = render("torso.toml", "torso_linear_split_n2", 2, linear + ["--brick-texels", "3000000"])
check("torso tet_linear, 2 ranks in sub-bricks of 3000000 texels, against one process, RMSE",
      compare(one, img)[0], lambda v: v <= 1e-5)
per = [json.load(open(os.path.join(out, "torso_linear_split_n2.json")))["distributed"]
       [f"rank_{r}"]["bricks"] for r in range(2)]
check(f"torso tet_linear sub-bricks per rank {per}, fewest", float(min(per)), lambda v: v >= 2)

# 8. More ranks than the data splits into: a clear error, non-zero exit; more ranks than image
#    rows in image mode: ranks without rows render nothing, the image is whole.
r = run([mpiexec, "-n", "9", "--oversubscribe", "--bind-to", "none", vmls, "render",
         os.path.join(scenes, "marschner_lobb.toml"), "--set", "volume.dims=[3,3,3]", *SMALL,
         "-o", os.path.join(out, "too_many.exr")], expect_ok=False)
said = "fewer than the 9 bricks of 9 ranks" in r.stderr
print(f"{'ok  ' if r.returncode != 0 and said else 'FAIL'} 9 ranks on 8 cells: exit "
      f"{r.returncode}, message {'given' if said else 'missing'}")
if r.returncode == 0 or not said:
    failures.append(f"9 ranks on 8 cells: exit {r.returncode}, stderr {r.stderr[-400:]}")
tiny = ["--set", "camera.width=8", "--set", "camera.height=3"]
one = render("marschner_lobb.toml", "ml_rows_one", 0, tiny)
img = render("marschner_lobb.toml", "ml_rows_n4", 4, tiny + ["--distribute", "image"])
check("ml image-parallel, 4 ranks on 3 rows against one process, RMSE", compare(one, img)[0],
      lambda v: v <= 1e-6)

# 9. The stats JSON of rank 0 has every rank's figures; a mesh's ranks hold parts of its hull
#    (fewer triangles each than the whole, which one process holds).
stats = json.load(open(os.path.join(out, "torso_n4.json")))
d = stats.get("distributed", {})
ranks = [d.get(f"rank_{r}", {}) for r in range(4)]
ok = d.get("ranks") == 4 and all(r.get("samples", 0) > 0 and "device_bytes" in r for r in ranks)
print(f"{'ok  ' if ok else 'FAIL'} stats JSON per-rank figures: {[r.get('samples') for r in ranks]}")
if not ok:
    failures.append(f"stats JSON distributed section: {d}")
whole = json.load(open(os.path.join(out, "torus_n1.json")))["distributed"]["rank_0"]["hull_triangles"]
parts = [json.load(open(os.path.join(out, "torus_n4.json")))["distributed"][f"rank_{r}"]
         ["hull_triangles"] for r in range(4)]
check(f"torus hull triangles per rank on 4 ranks {parts}, largest over the whole ({whole})",
      max(parts) / whole if whole else float("nan"), lambda v: 0 < v < 0.75)

if failures:
    print("\n".join(["", "failed:"] + failures))
    sys.exit(1)
print("all distributed checks passed")
