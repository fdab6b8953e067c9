#!/usr/bin/python3
"""The VTK peer: renders the 1.15M-tet bucky ball and the Utah torso with VTK 9.1's unstructured
volume renderers and with vmls, same camera, transfer function and size, in one run, and writes
the times and the images side by side to bench/results/vtk_peer.md.

VTK: vtkUnstructuredGridVolumeRayCastMapper (Bunyk ray caster) with
vtkUnstructuredGridPartialPreIntegration, and vtkProjectedTetrahedraMapper; unshaded (VTK cannot
shade unstructured volumes). vmls: the scene as is (MLS, shaded), MLS unshaded, and tet_linear
unshaded (linear in each tet, as VTK interpolates). Each VTK mapper renders once untimed (it builds
its structures), then --repeats timed renders (wall clock of renderWindow.Render() and
WaitForCompletion()); each vmls configuration renders --repeats times (GPU ms of the stats JSON,
and the process's wall time). The renderers take turns within each repeat. The best time counts.

Usage: xvfb-run -a /usr/bin/python3 bench/vtk_peer.py [--vmls build/src/app/vmls] [--size 512]
       [--repeats 3] [--scenes bucky_tets,torso] [--out bench/results]
Needs Debian's python3-vtk9 and python3-matplotlib (bash .ci/install), and out/data/bucky_1m.*
(bench/scene_data.sh, or the command in scenes/bucky_tets.toml).
"""
import argparse
import json
import os
import pathlib
import re
import subprocess
import sys
import time
import tomllib

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import vtk  # noqa: E402
from vtk.util import numpy_support  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
VMLS_CONFIGS = [  # key, reconstruction, mode, scene overrides
    ("vmls_mls_shaded", "vmls MLS", "shaded", []),
    ("vmls_mls", "vmls MLS", "unshaded", ["lighting.enabled=false"]),
    ("vmls_tet_linear", "vmls tet_linear", "unshaded",
     ["lighting.enabled=false", "reconstruction.method=tet_linear"]),
]
VTK_CONFIGS = [  # key, label
    ("vtk_bunyk", "VTK Bunyk + partial preintegration"),
    ("vtk_pt", "VTK projected tetrahedra"),
]
# The images every VTK image and vmls's own variants are compared with (8-bit, linear).
REFERENCES = ["vmls_tet_linear", "vmls_mls"]


def run(cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(map(str, cmd))}\n{r.stdout}{r.stderr}")
    return r.stdout


def vmls_info(vmls, scene):
    """The length unit (world units) and transfer range that vmls resolves for the scene."""
    text = run([vmls, "info", scene])
    unit = re.search(r"^length unit: +([0-9.eE+-]+) world units", text, re.M)
    tf = re.search(r"^tf range: +([0-9.eE+-]+) \.\. ([0-9.eE+-]+)", text, re.M)
    if not unit or not tf:
        sys.exit(f"unexpected vmls info output for {scene}:\n{text}")
    return float(unit.group(1)), (float(tf.group(1)), float(tf.group(2)))


def transfer_points(transfer, tf_range):
    """[(s, r, g, b, tau)] of the scene's [transfer] with its isosurfaces merged in as peaks, as
    scenes/README.md defines them (preint/transfer_function.h: mergeIsoPeaks)."""
    isos = transfer.get("iso", [])
    lo, hi = tf_range
    if "points" in transfer:
        base = [tuple(map(float, p)) for p in transfer["points"]]
    elif isos:
        base = [(lo, 0, 0, 0, 0), (hi, 0, 0, 0, 0)]
    else:
        base = [(lo, 1, 1, 1, 0), (hi, 1, 1, 1, 1)]
    s = np.array([p[0] for p in base])

    def at(x):
        return tuple(float(np.interp(x, s, [p[k] for p in base])) for k in range(1, 5))

    windows = []
    for iso in isos:
        v = float(iso["value"])
        w = float(iso.get("width", 0.01 * (hi - lo)))
        c = [float(x) for x in iso.get("color", [1, 1, 1])]
        windows.append((v - w, v, v + w, (*c, float(iso.get("tau", 1.0)))))
    points = {p[0]: p[1:] for p in base
              if not any(a < p[0] < b for a, _, b, _ in windows)}
    for a, v, b, peak in windows:
        points.setdefault(a, at(a))
        points.setdefault(b, at(b))
        points[v] = peak
    return [(x, *points[x]) for x in sorted(points)]


def read_tetgen(node_path):
    """A TetGen .node/.ele pair as a vtkUnstructuredGrid with the first node attribute as the
    point scalars."""
    def numbers(path):
        text = re.sub(r"#[^\n]*", "", path.read_text())
        return np.fromstring(text, dtype=np.float64, sep=" ")

    node = numbers(node_path)
    n, dim, attrs = int(node[0]), int(node[1]), int(node[2])
    bmark = int(node[3])
    rows = node[4:4 + n * (1 + dim + attrs + bmark)].reshape(n, 1 + dim + attrs + bmark)
    base = int(rows[0, 0])
    xyz = rows[:, 1:4]
    values = rows[:, 4]
    ele = numbers(node_path.with_suffix(".ele"))
    m, corners, eattrs = int(ele[0]), int(ele[1]), int(ele[2])
    erows = ele[3:3 + m * (1 + corners + eattrs)].reshape(m, 1 + corners + eattrs)
    tets = erows[:, 1:5].astype(np.int64) - base

    points = vtk.vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(xyz), deep=True))
    cells = vtk.vtkCellArray()
    offsets = numpy_support.numpy_to_vtkIdTypeArray(np.arange(0, 4 * m + 1, 4), deep=True)
    conn = numpy_support.numpy_to_vtkIdTypeArray(np.ascontiguousarray(tets.ravel()), deep=True)
    cells.SetData(offsets, conn)
    grid = vtk.vtkUnstructuredGrid()
    grid.SetPoints(points)
    grid.SetCells(vtk.VTK_TETRA, cells)
    scalars = numpy_support.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
    scalars.SetName("value")
    grid.GetPointData().SetScalars(scalars)
    return grid


def read_grid(scene_path, volume):
    path = (scene_path.parent / volume["file"]).resolve()
    if path.suffix == ".node":
        return read_tetgen(path), path
    if path.suffix != ".vtk":
        sys.exit(f"{scene_path}: vtk_peer reads TetGen (.node) and legacy VTK (.vtk) meshes only")
    reader = vtk.vtkUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.ReadAllScalarsOn()
    reader.Update()
    grid = reader.GetOutput()
    name = volume.get("array")
    if name:
        if grid.GetPointData().GetArray(name) is None:
            sys.exit(f"{path}: no point array '{name}'")
        grid.GetPointData().SetActiveScalars(name)
    return grid, path


class VtkView:
    """One VTK mapper in its own render window, set up as the scene's camera and transfer
    function say."""

    def __init__(self, kind, grid, scene, points, unit, size):
        self.window = vtk.vtkRenderWindow()
        self.window.SetSize(size, size)
        self.window.SetMultiSamples(0)
        self.renderer = vtk.vtkRenderer()
        self.renderer.SetBackground(0, 0, 0)
        self.window.AddRenderer(self.renderer)

        # Projected tetrahedra keep the opacity per vertex in 8 bits, clamped to [0, 1], and use
        # opacity / unit distance as the attenuation, as the ray caster does: scaling both by
        # 1 / max(1, max tau) keeps the attenuation and fits the peaks' tau into the 8 bits.
        scale = max(1.0, max(p[4] for p in points)) if kind == "vtk_pt" else 1.0
        color = vtk.vtkColorTransferFunction()
        color.SetColorSpaceToRGB()
        opacity = vtk.vtkPiecewiseFunction()
        for s, r, g, b, tau in points:
            color.AddRGBPoint(s, r, g, b)
            opacity.AddPoint(s, tau / scale)
        prop = vtk.vtkVolumeProperty()
        prop.SetColor(color)
        prop.SetScalarOpacity(opacity)
        prop.SetScalarOpacityUnitDistance(unit / scale)
        prop.SetInterpolationTypeToLinear()
        prop.ShadeOff()

        if kind == "vtk_bunyk":
            mapper = vtk.vtkUnstructuredGridVolumeRayCastMapper()
            mapper.SetRayIntegrator(vtk.vtkUnstructuredGridPartialPreIntegration())
            mapper.SetAutoAdjustSampleDistances(0)
            mapper.SetImageSampleDistance(1.0)
        else:
            mapper = vtk.vtkProjectedTetrahedraMapper()
        mapper.SetInputData(grid)
        self.mapper = mapper
        volume = vtk.vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(prop)
        self.renderer.AddVolume(volume)

        cam = scene["camera"]
        camera = self.renderer.GetActiveCamera()
        camera.SetPosition(*cam["eye"])
        camera.SetFocalPoint(*cam["target"])
        camera.SetViewUp(*cam.get("up", [0, 0, 1]))
        camera.SetViewAngle(cam.get("fov", 30))
        camera.OrthogonalizeViewUp()
        if kind == "vtk_bunyk":
            # The ray caster casts through pixel corners, vmls through pixel centres: half a
            # pixel of window centre (in [-1, 1] units) makes them cast the same rays.
            camera.SetWindowCenter(1.0 / size, 1.0 / size)
        self.renderer.ResetCameraClippingRange()

    def render(self):
        """Wall milliseconds of one full render."""
        self.renderer.GetActiveCamera().Modified()
        t0 = time.perf_counter()
        self.window.Render()
        self.window.WaitForCompletion()
        return 1e3 * (time.perf_counter() - t0)

    def image(self):
        """The last frame as linear RGB in [0, 1], row 0 at the top."""
        w, h = self.window.GetSize()
        data = vtk.vtkUnsignedCharArray()
        self.window.GetPixelData(0, 0, w - 1, h - 1, 1, data, 0)
        rgb = numpy_support.vtk_to_numpy(data).reshape(h, w, 3)
        return rgb[::-1].astype(np.float64) / 255.0


def srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def rmse(a, b):
    """As vmls compare: over the RGB of the premultiplied images (over black)."""
    return float(np.sqrt(np.mean((a - b) ** 2)))


def small(img, px):
    """Box-filtered down to at most px pixels across."""
    f = max(1, img.shape[0] // px)
    h, w = img.shape[0] // f * f, img.shape[1] // f * f
    return img[:h, :w].reshape(h // f, f, w // f, f, 3).mean(axis=(1, 3))


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vmls", default=str(ROOT / "build/src/app/vmls"))
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--scenes", default="bucky_tets,torso")
    p.add_argument("--out", default=str(ROOT / "bench/results"))
    args = p.parse_args()
    if args.repeats < 1 or args.size < 8:
        sys.exit("vtk_peer: --repeats must be >= 1 and --size >= 8")
    vmls = pathlib.Path(args.vmls).resolve()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    work = ROOT / "out/vtk_peer"
    work.mkdir(parents=True, exist_ok=True)
    vtk.vtkObject.GlobalWarningDisplayOff()  # Mesa's OpenGL warnings would flood the output

    rows, figures, device, notes = [], [], "?", []
    for name in args.scenes.split(","):
        scene_path = ROOT / "scenes" / f"{name}.toml"
        scene = tomllib.loads(scene_path.read_text())
        unit, tf_range = vmls_info(vmls, scene_path)
        points = transfer_points(scene.get("transfer", {}), tf_range)
        t0 = time.perf_counter()
        grid, data_path = read_grid(scene_path, scene["volume"])
        read_ms = 1e3 * (time.perf_counter() - t0)
        print(f"{name}: {grid.GetNumberOfCells()} tets, {grid.GetNumberOfPoints()} vertices "
              f"read in {read_ms:.0f} ms; unit {unit:g}; {len(points)} transfer points",
              flush=True)
        notes.append(f"- `{name}`: {grid.GetNumberOfCells():,} tets, "
                     f"{grid.GetNumberOfPoints():,} vertices (`{os.path.relpath(data_path, ROOT)}`"
                     f"), length unit {unit:g} world units, {len(points)} transfer-function points"
                     f" after merging the isosurface peaks.")

        views, first = {}, {}
        for key, label in VTK_CONFIGS:
            views[key] = VtkView(key, grid, scene, points, unit, args.size)
            first[key] = views[key].render()  # builds the mapper's structures
            print(f"  {key}: first render {first[key]:.0f} ms", flush=True)
        if not views["vtk_pt"].mapper.IsSupported(views["vtk_pt"].window):
            sys.exit("vtk_peer: projected tetrahedra are not supported by this OpenGL")
        notes[-1] += (f" The VTK ray caster used {views['vtk_bunyk'].mapper.GetNumberOfThreads()}"
                      " threads.")

        times = {k: [] for k, *_ in VMLS_CONFIGS + VTK_CONFIGS}
        walls = {k: [] for k, *_ in VMLS_CONFIGS}
        order = [("vtk", VTK_CONFIGS[0]), ("vmls", VMLS_CONFIGS[0]), ("vtk", VTK_CONFIGS[1]),
                 ("vmls", VMLS_CONFIGS[1]), ("vmls", VMLS_CONFIGS[2])]
        for r in range(args.repeats):
            turn = order[r % len(order):] + order[:r % len(order)]
            for side, config in turn:
                key = config[0]
                if side == "vtk":
                    times[key].append(views[key].render())
                    print(f"  {key}: {times[key][-1]:.0f} ms", flush=True)
                    continue
                exr = work / f"{name}_{key}.exr"
                sets = [f"camera.width={args.size}", f"camera.height={args.size}"] + config[3]
                t1 = time.perf_counter()
                run([vmls, "render", scene_path, "-o", exr] +
                    [a for s in sets for a in ("--set", s)])
                walls[key].append(1e3 * (time.perf_counter() - t1))
                stats = json.loads(exr.with_suffix(".json").read_text())
                device = stats.get("device", device)
                times[key].append(stats["render_ms"])
                print(f"  {key}: GPU {times[key][-1]:.0f} ms, wall {walls[key][-1]:.0f} ms",
                      flush=True)

        images = {}
        for key, *_ in VMLS_CONFIGS:
            png = plt.imread(str(work / f"{name}_{key}.png"))[..., :3].astype(np.float64)
            images[key] = srgb_to_linear(png)
        for key, _ in VTK_CONFIGS:
            images[key] = views[key].image()

        labels = {k: (lab, mode) for k, lab, mode, _ in VMLS_CONFIGS}
        labels.update({k: (lab, "unshaded") for k, lab in VTK_CONFIGS})
        for key in [k for k, *_ in VMLS_CONFIGS] + [k for k, _ in VTK_CONFIGS]:
            errors = ["-" if key == ref else f"{rmse(images[key], images[ref]):.4f}"
                      for ref in REFERENCES]
            wall = (f"{min(walls[key]):.0f} (process)" if key in walls
                    else f"{first[key]:.0f} (first render)")
            rows.append((name, *labels[key], f"{min(times[key]):.0f}", wall, *errors))
            if key in ("vmls_mls_shaded", "vtk_bunyk"):
                print(f"{name}: {labels[key][0]} ({labels[key][1]}) {min(times[key]):.0f} ms",
                      flush=True)

        keys = [k for k, *_ in VMLS_CONFIGS] + [k for k, _ in VTK_CONFIGS]
        fig, axes = plt.subplots(1, len(keys), figsize=(2.6 * len(keys), 3.0), dpi=100)
        for ax, key in zip(axes, keys):
            ax.imshow(linear_to_srgb(small(images[key], 256)), interpolation="nearest")
            ax.set_title(f"{labels[key][0]}\n{labels[key][1]}, {min(times[key]):.0f} ms",
                         fontsize=8)
            ax.axis("off")
        fig.tight_layout()
        figure = out / f"vtk_peer_{name}.png"
        fig.savefig(figure)
        plt.close(fig)
        figures.append((name, figure.name))
        del views

    write_markdown(out / "vtk_peer.md", args, rows, figures, notes, device)
    print(f"wrote {out / 'vtk_peer.md'} and {', '.join(f for _, f in figures)}")


def write_markdown(path, args, rows, figures, notes, device):
    cores = subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    lines = [
        "# The VTK peer: VTK 9.1's unstructured volume renderers against vmls",
        "",
        f"Measured by `xvfb-run -a /usr/bin/python3 bench/vtk_peer.py --size {args.size} "
        f"--repeats {args.repeats}` on {cores} cores, {time.strftime('%Y-%m-%d', time.gmtime())},"
        f" VTK {vtk.vtkVersion.GetVTKVersion()} (Mesa under Xvfb), vmls on {device}; "
        f"{args.size}x{args.size}, the same camera (eye, target, up, vertical fov of the scene"
        " file), transfer function and black background for every renderer.",
        "",
        "| scene | renderer | mode | time ms | wall ms | RMSE vs vmls tet_linear | "
        "RMSE vs vmls MLS |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    lines += [
        "",
        f"Time: the best of {args.repeats} renders, the renderers taking turns. vmls: GPU time "
        "of the stats JSON (`render_ms`); wall ms is the whole `vmls render` process (reading "
        "the mesh, building supports, octree, hull and tables, rendering, writing). VTK: wall "
        "clock of `renderWindow.Render()` and `WaitForCompletion()` after an untimed first "
        "render, whose time (building the mapper's structures) is the wall ms column. The VTK "
        "ray caster runs on the CPU threads, vmls on lavapipe's: the same cores.",
        "",
        "RMSE: over the RGB of the images over black (premultiplied, as `vmls compare`), in "
        "linear colour from 8-bit images: VTK's frame buffer (linear, 8 bits) and vmls's PNG "
        "(sRGB, 8 bits, decoded to linear), so about 0.002 of it is quantisation. VTK cannot "
        "shade unstructured volumes, so the shaded vmls image has no like-for-like peer; "
        "`tet_linear` interpolates linearly in each tet, as both VTK mappers do.",
        "",
        "## How the scene maps onto VTK",
        "",
        "- Camera: `SetPosition(eye)`, `SetFocalPoint(target)`, `SetViewUp(up)`, "
        "`SetViewAngle(fov)` (vertical, as in vmls), `OrthogonalizeViewUp()`; square image.",
        "- Transfer function: the scene's `[transfer] points` with every `[[transfer.iso]]` "
        "merged in as its triangular peak (the rule of `scenes/README.md`), as RGB points of a "
        "`vtkColorTransferFunction` and `tau` as the points of the scalar-opacity "
        "`vtkPiecewiseFunction`; both are clamped beyond their ends, as in vmls.",
        "- Opacity: VTK's unstructured renderers read the scalar opacity as an attenuation "
        "coefficient, `opacity / ScalarOpacityUnitDistance` per world unit; vmls's extinction "
        "is `tau / unit` per world unit, `unit` its length unit (the median nearest-neighbour "
        "distance of the vertices, from `vmls info`). So opacity = tau and "
        "`SetScalarOpacityUnitDistance(unit)`. The emission model is the same: colour c "
        "emitted in proportion to the extinction (`∫ T c tau dt`). Projected tetrahedra store "
        "the opacity per vertex in 8 bits clamped to [0, 1]: for them both opacity and unit "
        "distance are divided by max(1, max tau), which keeps the attenuation; they still "
        "quantise small taus (the faint volumes) and evaluate the transfer function only at "
        "the vertices, so narrow isosurface peaks between vertices are missed.",
        "- Bunyk ray caster: `vtkUnstructuredGridVolumeRayCastMapper` with "
        "`vtkUnstructuredGridPartialPreIntegration` (exact for piecewise-linear transfer "
        "functions along each tet segment), image sample distance 1, no automatic adjustment. "
        "It casts its rays through the pixels' corners, vmls through their centres: its camera's "
        "window centre is moved by half a pixel so both cast the same rays (on the torso at "
        "128², this takes the RMSE against vmls tet_linear from 0.025 to 0.007). Projected "
        "tetrahedra are rasterised at pixel centres and need no shift.",
        "- Data: the same files vmls reads (TetGen `.node`/`.ele`, the first node attribute as "
        "the scalar; legacy VTK with the scene's `array` as the scalar).",
        "",
    ] + notes + [""]
    for name, fig in figures:
        lines += [f"## {name}", "", f"![{name}]({fig})", ""]
    path.write_text("\n".join(lines), encoding="utf-8")


if __name__ == "__main__":
    main()
