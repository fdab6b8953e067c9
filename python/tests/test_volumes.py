"""Meshes, points and curvilinear grids from memory and from pyvista, and vmls.load: each renders
as the same data read from its file by vmls render's reader (RMSE 0)."""

import numpy as np
import pytest

import vmls
from conftest import DATA, ROOT, rmse, small

try:
    import pyvista
except ImportError:  # a test that needs it fails and says how to get it
    pyvista = None


def need_pyvista():
    if pyvista is None:
        pytest.fail("pyvista is not installed: bash .ci/install sets up .venv with it, and CMake "
                    "runs the Python tests with .venv/bin/python")


def render(scene, size=48):
    image, stats = small(scene, size).render(validate=True)
    assert np.all(np.isfinite(image)) and float(image[..., 3].max()) > 0.05
    return image, stats


def scene_image(name, size=48):
    return render(vmls.Scene.from_toml(ROOT / "scenes" / name), size)


def with_volume(name, volume, size=48):
    scene = vmls.Scene.from_toml(ROOT / "scenes" / name)
    range_ = scene.get("volume.range")
    scene.volume = volume
    if range_ is not None:
        scene.set("volume.range", range_)
    return render(scene, size)


def read_tetgen(base):
    """TetGen .node (x y z value) and .ele with numpy: a reader independent of vmls's."""
    with open(f"{base}.node") as f:
        lines = [l for l in f if l.strip() and not l.lstrip().startswith("#")]
    node = np.loadtxt(lines[1:], dtype=np.float64)
    with open(f"{base}.ele") as f:
        lines = [l for l in f if l.strip() and not l.lstrip().startswith("#")]
    ele = np.loadtxt(lines[1:], dtype=np.int64)
    first = int(node[0, 0])
    return node[:, 1:4], ele[:, 1:5] - first, node[:, 4]


def test_torso_from_pyvista_renders_as_the_file():
    need_pyvista()
    file_image, file_stats = scene_image("torso.toml")
    grid = pyvista.read(DATA / "utah_torso_tet" / "utahtorso_lowres_voltage_tets.vtk")
    assert isinstance(grid, pyvista.UnstructuredGrid)
    mesh = vmls.from_pyvista(grid)
    assert isinstance(mesh, vmls.Mesh)
    image, stats = with_volume("torso.toml", mesh)
    assert rmse(image, file_image) == 0.0
    assert stats["mls_evaluations"] == file_stats["mls_evaluations"]


def test_a_legacy_file_vtk_writes_with_field_data_renders_as_the_original(tmp_path):
    # VTK's own legacy writer, BINARY and ASCII, with the data set's FIELD data (a time value)
    # before POINTS: vmls render's reader reads it as the original file.
    need_pyvista()
    file_image, _ = scene_image("torso.toml")
    grid = pyvista.read(DATA / "utah_torso_tet" / "utahtorso_lowres_voltage_tets.vtk")
    grid.field_data["TimeValue"] = np.array([0.5])
    for binary in (True, False):
        path = tmp_path / f"torso_{'binary' if binary else 'ascii'}.vtk"
        grid.save(path, binary=binary)
        assert b"FIELD FieldData" in path.read_bytes()[:4096]
        image, _ = with_volume("torso.toml", vmls.load(path))
        assert rmse(image, file_image) == 0.0, path.name


def test_bucky_tets_as_a_pyvista_unstructured_grid_renders_as_the_file():
    need_pyvista()
    file_image, _ = scene_image("bucky_tets.toml")
    xyz, tets, values = read_tetgen(ROOT / "out" / "data" / "bucky_1m")
    assert len(tets) > 1_000_000
    grid = pyvista.UnstructuredGrid({pyvista.CellType.TETRA: tets}, xyz)
    grid.point_data["trilinear"] = values
    image, _ = with_volume("bucky_tets.toml", vmls.from_pyvista(grid))
    assert rmse(image, file_image) == 0.0


def test_mixed_cells_are_split_counted_and_skipped():
    need_pyvista()
    cube = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                     [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=float)
    pts = np.vstack([cube, [[0.5, 0.5, 2.0]]])
    grid = pyvista.UnstructuredGrid({pyvista.CellType.HEXAHEDRON: np.array([np.arange(8)]),
                                     pyvista.CellType.PYRAMID: np.array([[4, 5, 6, 7, 8]]),
                                     pyvista.CellType.TRIANGLE: np.array([[1, 2, 8]])}, pts)
    grid.point_data["f"] = np.arange(9.0)
    with pytest.warns(UserWarning, match="1 cells skipped: not linear solids"):
        mesh = vmls.from_pyvista(grid)
    # The hexahedron is 6 tets, the pyramid 2, sharing the split of their common face.
    assert "8 tets" in repr(mesh)
    only_triangles = pyvista.UnstructuredGrid({pyvista.CellType.TRIANGLE: np.array([[0, 1, 2]])},
                                              pts)
    only_triangles.point_data["f"] = np.arange(9.0)
    with pytest.raises(ValueError, match="no cell is a linear solid"):
        vmls.from_pyvista(only_triangles)


def test_image_data_from_pyvista_renders_as_the_raw_file(tmp_path):
    need_pyvista()
    file_image, _ = scene_image("bucky.toml")
    scene = vmls.Scene.from_toml(ROOT / "scenes" / "bucky.toml")
    values = np.fromfile(scene.get("volume.file"), dtype=np.uint8)
    nx, ny, nz = scene.get("volume.dims")
    image_data = pyvista.ImageData(dimensions=(nx, ny, nz), spacing=scene.get("volume.spacing"),
                                   origin=scene.get("volume.origin"))
    image_data.point_data["density"] = values
    grid = vmls.from_pyvista(image_data)
    assert isinstance(grid, vmls.Grid) and grid.dims == (nx, ny, nz)
    image, _ = with_volume("bucky.toml", grid)
    assert rmse(image, file_image) == 0.0
    # The same image as a legacy VTK STRUCTURED_POINTS file written by VTK, BINARY and ASCII.
    for binary in (True, False):
        path = tmp_path / f"bucky_{'binary' if binary else 'ascii'}.vtk"
        image_data.save(path, binary=binary)
        assert b"STRUCTURED_POINTS" in path.read_bytes()[:4096]
        legacy = vmls.load(path)
        assert isinstance(legacy, vmls.Grid) and legacy.dims == (nx, ny, nz)
        image, _ = with_volume("bucky.toml", legacy)
        assert rmse(image, file_image) == 0.0, path.name
    # vmls.load reads the same raw file with the scene's keys.
    loaded = vmls.load(scene.get("volume.file"), dims=[nx, ny, nz], dtype="u8",
                       spacing=scene.get("volume.spacing"), origin=scene.get("volume.origin"))
    image, _ = with_volume("bucky.toml", loaded)
    assert rmse(image, file_image) == 0.0


def test_scattered_points_render_as_an_xyzf_file(tmp_path):
    rng = np.random.default_rng(7)
    xyz = rng.uniform(-1.0, 1.0, (3000, 3))
    values = np.exp(-3.0 * np.sum(xyz**2, axis=1))
    path = tmp_path / "blob.xyzf"
    np.savetxt(path, np.column_stack([xyz, values]), fmt="%.17g")
    from_file = vmls.Scene()  # the default transfer function spans the data
    from_file.volume = vmls.load(path)
    file_image, _ = render(from_file, 32)
    scene = vmls.Scene()
    scene.volume = vmls.Points(xyz, values)
    image, _ = render(scene, 32)
    assert rmse(image, file_image) == 0.0
    if pyvista is not None:
        cloud = pyvista.PolyData(xyz)
        cloud.point_data["f"] = values
        scene.volume = vmls.from_pyvista(cloud)
        image, _ = render(scene, 32)
        assert rmse(image, file_image) == 0.0
        # Legacy POLYDATA (points and their VERTICES) written by VTK.
        cloud.save(tmp_path / "cloud.vtk", binary=True)
        scene.volume = vmls.load(tmp_path / "cloud.vtk")
        assert isinstance(scene.volume, vmls.Points)
        image, _ = render(scene, 32)
        assert rmse(image, file_image) == 0.0


def write_plot3d(base, xyz, q):
    """A whole-grid PLOT3D pair (little-endian float32, no record markers): xyz (ni, nj, nk, 3),
    q (ni, nj, nk, 5)."""
    ni, nj, nk = xyz.shape[:3]
    dims = np.array([ni, nj, nk], dtype="<i4")
    with open(f"{base}.x", "wb") as f:
        dims.tofile(f)
        for c in range(3):
            xyz[..., c].transpose(2, 1, 0).astype("<f4").tofile(f)
    with open(f"{base}.q", "wb") as f:
        dims.tofile(f)
        np.array([0.5, 0.0, 1000.0, 0.0], dtype="<f4").tofile(f)
        for c in range(5):
            q[..., c].transpose(2, 1, 0).astype("<f4").tofile(f)


def test_curvilinear_grid_renders_as_its_plot3d_file(tmp_path):
    ni, nj, nk = 12, 10, 8
    i, j, k = np.meshgrid(np.arange(ni), np.arange(nj), np.arange(nk), indexing="ij")
    # A sheared, bent box: a curvilinear grid, not a regular one.
    x = i * 0.1 + 0.02 * j
    y = j * 0.1 + 0.03 * np.sin(i * 0.5)
    z = k * 0.12 + 0.01 * i
    xyz = np.stack([x, y, z], axis=-1).astype(np.float32).astype(np.float64)
    density = (1.0 + np.sin(x * 4.0) * np.cos(y * 3.0) + z).astype(np.float32)
    q = np.stack([density, density, density, density, density * 3.0], axis=-1)
    write_plot3d(tmp_path / "bent", xyz, q)
    from_file = vmls.Scene.from_toml(ROOT / "scenes" / "bluntfin.toml")
    from_file.volume = vmls.load(tmp_path / "bent.x", solution=tmp_path / "bent.q",
                                 array="density")
    file_image, _ = render(from_file, 32)
    scene = vmls.Scene.from_toml(ROOT / "scenes" / "bluntfin.toml")
    scene.volume = vmls.Curvilinear(xyz, density.astype(np.float64))
    image, _ = render(scene, 32)
    assert rmse(image, file_image) == 0.0
    need_pyvista()
    structured = pyvista.StructuredGrid(x.astype(np.float32).astype(np.float64),
                                        y.astype(np.float32).astype(np.float64),
                                        z.astype(np.float32).astype(np.float64))
    structured.point_data["density"] = density.transpose(2, 1, 0).reshape(-1)
    scene.volume = vmls.from_pyvista(structured)
    image, _ = render(scene, 32)
    assert rmse(image, file_image) == 0.0
    # Legacy STRUCTURED_GRID written by VTK, BINARY and ASCII.
    for binary in (True, False):
        path = tmp_path / f"bent_{'binary' if binary else 'ascii'}.vtk"
        structured.save(path, binary=binary)
        assert b"STRUCTURED_GRID" in path.read_bytes()[:4096]
        scene.volume = vmls.load(path)
        assert isinstance(scene.volume, vmls.Curvilinear)
        image, _ = render(scene, 32)
        # VTK's ASCII writer rounds floats to 9 significant digits: not lossless.
        assert rmse(image, file_image) <= (0.0 if binary else 1e-5), path.name


def test_rectilinear_grid_renders_as_the_same_curvilinear_grid(tmp_path):
    need_pyvista()
    x = np.array([0.0, 0.1, 0.25, 0.3, 0.5, 0.8])
    y = np.array([0.0, 0.2, 0.3, 0.45, 0.6])
    z = np.array([0.0, 0.15, 0.3, 0.5])
    grid = pyvista.RectilinearGrid(x, y, z)
    px, py, pz = np.asarray(grid.points).T
    grid.point_data["f"] = np.sin(5 * px) + py * pz
    grid.save(tmp_path / "rect.vtk", binary=True)
    assert b"RECTILINEAR_GRID" in (tmp_path / "rect.vtk").read_bytes()[:4096]
    loaded = vmls.load(tmp_path / "rect.vtk")
    assert isinstance(loaded, vmls.Curvilinear)
    scene = vmls.Scene()  # the default transfer function spans the data
    scene.volume = loaded
    file_image, _ = render(scene, 32)
    xyz = np.asarray(grid.points).reshape(len(z), len(y), len(x), 3).transpose(2, 1, 0, 3)
    values = np.asarray(grid.point_data["f"]).reshape(len(z), len(y), len(x)).transpose(2, 1, 0)
    scene.volume = vmls.Curvilinear(xyz, values)
    image, _ = render(scene, 32)
    assert rmse(image, file_image) == 0.0


def test_bluntfin_loads_as_the_scene_reads_it():
    file_image, _ = scene_image("bluntfin.toml", 32)
    scene = vmls.Scene.from_toml(ROOT / "scenes" / "bluntfin.toml")
    volume = vmls.load(scene.get("volume.file"), solution=scene.get("volume.solution"),
                       array="density")
    assert isinstance(volume, vmls.Curvilinear)
    image, _ = with_volume("bluntfin.toml", volume, 32)
    assert rmse(image, file_image) == 0.0


def test_scene_keys_round_trip(tmp_path):
    scene = vmls.Scene()
    scene.set("camera.width", 256)
    scene.set("integration.scheme", "standard")
    scene.set("lighting.enabled", True)
    scene.set("lighting.lights", [{"direction": [1.0, -1.0, 0.5], "intensity": 0.8}])
    assert scene.get("camera.width") == 256
    assert scene.get("integration.scheme") == "standard"
    assert scene.get("lighting.lights")[0]["intensity"] == 0.8
    text = scene.to_toml(tmp_path / "saved.toml")
    assert "width = 256" in text and 'scheme = "standard"' in text
    again = vmls.Scene.from_toml(tmp_path / "saved.toml")
    assert again.to_toml() == text
    assert again.get("lighting.lights") == scene.get("lighting.lights")
    assert "camera" in str(again) and "width = 256" in str(again)
