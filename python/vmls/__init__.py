"""vmls from Python: render numpy arrays, pyvista/VTK datasets and scene files with Volume MLS
ray casting (Ledergerber et al. 2008) on a Vulkan device.

    import numpy as np, vmls
    scene = vmls.Scene.from_toml("scenes/marschner_lobb.toml")
    scene.volume = vmls.Grid(np.load("density.npy"), spacing=(0.5, 0.5, 1.0))
    scene.set("camera.width", 256)
    image, stats = scene.render()          # float32 (H, W, 4), premultiplied RGBA
    image.save("out/density.exr")          # and .png beside it, like vmls render

The scene has the sections and keys of the TOML scene files (scenes/README.md) and is checked by
the same reader: a bad key or value raises vmls.Error (a ValueError) with the message vmls render
prints for --set.
"""

from __future__ import annotations

import json
import math
import os
import tomllib
import warnings
from typing import Any, Callable, Optional

import numpy as np

from . import _vmls

__version__ = _vmls.__version__
__all__ = [
    "Error", "Scene", "Grid", "Points", "Mesh", "Curvilinear", "Image", "load", "from_pyvista",
    "save", "devices",
]

# VTK's linear solids, the cells the readers split into tets: tetra .. pyramid.
_VTK_TETRA, _VTK_PYRAMID = 10, 14

#: Raised for bad input (a ValueError): the message names the key, file or array and the problem.
Error = _vmls.Error


def _numeric(array: Any, what: str) -> np.ndarray:
    """`array` as a numpy array of real numbers (ints, unsigned ints or floats)."""
    a = np.asarray(array)
    if a.dtype.kind not in "iuf":
        raise Error(f"{what}: dtype {a.dtype} is not a real number type "
                    "(expected integers or floats)")
    return a


def _shape_error(what: str, expected: str, a: np.ndarray) -> Error:
    return Error(f"{what}: expected shape {expected}, got {tuple(a.shape)}")


def _triple(value: Any, what: str) -> tuple[float, float, float]:
    t = tuple(float(v) for v in np.asarray(value, dtype=np.float64).reshape(-1))
    if len(t) != 3:
        raise Error(f"{what}: expected three numbers (x, y, z), got {len(t)}")
    return t  # type: ignore[return-value]


class _Volume:
    """Samples a scene can render; assign one to Scene.volume."""

    _volume: "_vmls.Volume"

    @classmethod
    def _wrap(cls, volume: "_vmls.Volume") -> "_Volume":
        kinds = {"grid": Grid, "points": Points, "mesh": Mesh, "curvilinear": Curvilinear}
        obj = object.__new__(kinds[volume.kind])
        obj._volume = volume
        obj._source = None
        return obj

    @property
    def value_range(self) -> tuple[float, float]:
        """The smallest and largest sample value."""
        lo, hi = self._volume.value_range
        return float(lo), float(hi)

    def __repr__(self) -> str:
        return f"<vmls.{type(self).__name__}: {self._volume.summary}>"


class Grid(_Volume):
    """A regular grid: `values` of shape (nz, ny, nx), x fastest (as raw files store it); sample
    (i, j, k) = values[k, j, i] sits at origin + (i, j, k) * spacing.

    A C-contiguous float32 array is not copied: the renderer reads it where it is (keep it
    unchanged while a render runs). Other real dtypes are converted to float32 once.
    """

    def __init__(self, values: Any, spacing: Any = (1.0, 1.0, 1.0),
                 origin: Any = (0.0, 0.0, 0.0)) -> None:
        a = _numeric(values, "vmls.Grid values")
        if a.ndim != 3:
            raise _shape_error("vmls.Grid values", "(nz, ny, nx)", a)
        spacing = _triple(spacing, "vmls.Grid spacing")
        origin = _triple(origin, "vmls.Grid origin")
        # The scene reader's checks and messages for [volume] dims, spacing and origin.
        for key, value in (("dims", a.shape[::-1]), ("spacing", spacing), ("origin", origin)):
            _vmls.check_value("vmls.Grid", f"volume.{key}={_toml_value(value)}")
        if a.dtype != np.float32 or not a.flags.c_contiguous:
            a = np.ascontiguousarray(a, dtype=np.float32)
        self._volume = _vmls.make_grid(a, spacing, origin)
        self._source = a  # keeps the borrowed samples alive with the grid

    @property
    def values(self) -> np.ndarray:
        """The samples (nz, ny, nx): the array given when it was used as is."""
        if self._source is None:
            raise Error("the samples of a loaded grid stay inside vmls; load the file with "
                        "numpy to look at them")
        return self._source

    @property
    def dims(self) -> tuple[int, int, int]:
        """Samples per axis (nx, ny, nz)."""
        return tuple(self._volume.dims)  # type: ignore[return-value]

    @property
    def spacing(self) -> tuple[float, float, float]:
        return tuple(self._volume.spacing)  # type: ignore[return-value]

    @property
    def origin(self) -> tuple[float, float, float]:
        return tuple(self._volume.origin)  # type: ignore[return-value]

    @property
    def samples_address(self) -> int:
        """The address the renderer reads the samples from (the array's own when borrowed)."""
        return int(self._volume.samples_address)


def _points(xyz: Any, what: str) -> np.ndarray:
    a = _numeric(xyz, what)
    if a.ndim != 2 or a.shape[1] != 3:
        raise _shape_error(what, "(n, 3)", a)
    return np.ascontiguousarray(a, dtype=np.float64)


def _values(values: Any, n: int, what: str) -> np.ndarray:
    a = _numeric(values, what)
    if a.ndim != 1:
        raise _shape_error(what, f"({n},)", a)
    return np.ascontiguousarray(a, dtype=np.float64)


class Points(_Volume):
    """Scattered samples: positions `xyz` (n, 3) and one value each (n,)."""

    def __init__(self, xyz: Any, values: Any, *, value_name: str = "values") -> None:
        p = _points(xyz, "vmls.Points xyz")
        v = _values(values, len(p), "vmls.Points values")
        self._volume = _vmls.make_mesh(p, None, v, "vmls.Points", value_name, 0)
        self._source = None


class Mesh(_Volume):
    """A tetrahedral mesh: `points` (n, 3), `cells` (m, 4) point indices of tetrahedra, one value
    per point (n,). The vertices are the MLS samples; the boundary faces bound the rays.
    Inverted tets are reoriented, as the file readers do.
    """

    def __init__(self, points: Any, cells: Any, values: Any, *, value_name: str = "values",
                 skipped_cells: int = 0) -> None:
        p = _points(points, "vmls.Mesh points")
        c = _numeric(cells, "vmls.Mesh cells")
        if c.dtype.kind == "f":
            raise Error(f"vmls.Mesh cells: dtype {c.dtype} is not an integer type "
                        "(cells are point indices)")
        if c.ndim != 2 or c.shape[1] != 4:
            raise _shape_error("vmls.Mesh cells", "(m, 4) (tetrahedra)", c)
        c = np.ascontiguousarray(c, dtype=np.int64)
        v = _values(values, len(p), "vmls.Mesh values")
        self._volume = _vmls.make_mesh(p, c, v, "vmls.Mesh", value_name, int(skipped_cells))
        self._source = None


class Curvilinear(_Volume):
    """A curvilinear (structured) grid: positions `xyz` of shape (ni, nj, nk, 3) and values of
    shape (ni, nj, nk); point (i, j, k) is xyz[i, j, k]. Each cell is split into 5 tets, and the
    grid neighbours give the ellipsoid supports, as for PLOT3D files.
    """

    def __init__(self, xyz: Any, values: Any, *, value_name: str = "values") -> None:
        x = _numeric(xyz, "vmls.Curvilinear xyz")
        if x.ndim != 4 or x.shape[3] != 3:
            raise _shape_error("vmls.Curvilinear xyz", "(ni, nj, nk, 3)", x)
        v = _numeric(values, "vmls.Curvilinear values")
        if v.shape != x.shape[:3]:
            raise _shape_error("vmls.Curvilinear values", str(tuple(x.shape[:3])), v)
        ni, nj, nk = x.shape[:3]
        # vmls stores i fastest (as PLOT3D does): index i + ni * (j + nj * k).
        xs = np.ascontiguousarray(x.transpose(2, 1, 0, 3), dtype=np.float64).reshape(-1, 3)
        vs = np.ascontiguousarray(v.transpose(2, 1, 0), dtype=np.float64).reshape(-1)
        self._volume = _vmls.make_curvilinear(xs, vs, (ni, nj, nk), value_name)
        self._source = None


def _toml_value(value: Any) -> str:
    """A Python value in TOML syntax, as --set takes it."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        f = float(value)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if isinstance(value, (str, os.PathLike)):
        return json.dumps(os.fspath(value))
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise Error(f"cannot write a {type(value).__name__} as a scene value "
                "(use numbers, strings, booleans, lists and dicts)")


class Image(np.ndarray):
    """A rendered image: float32 (height, width, 4), linear premultiplied RGBA, row 0 at the top
    (as the EXR). Notebooks show it (over black, sRGB, as the PNG preview)."""

    def _repr_png_(self) -> Optional[bytes]:
        if self.ndim != 3 or self.shape[2] != 4:
            return None  # a slice of an image: numpy's own display
        return _vmls.encode_png(np.ascontiguousarray(self, dtype=np.float32))

    def save(self, path: str | os.PathLike, stats: Optional[dict] = None) -> str:
        """See vmls.save."""
        return save(path, self, stats)


def save(path: str | os.PathLike, image: Any, stats: Optional[dict] = None) -> str:
    """Writes `image` as vmls render does: PATH (.exr, float RGBA), the PNG preview beside it
    and, given the stats of its render, the stats JSON. Returns the PNG's path."""
    a = np.ascontiguousarray(image, dtype=np.float32)
    if a.ndim != 3 or a.shape[2] != 4:
        raise _shape_error("the image", "(height, width, 4)", a)
    exr = os.fspath(path)
    if not exr.lower().endswith(".exr"):
        exr = os.path.splitext(exr)[0] + ".exr"
    png = _vmls.write_images(exr, a)
    if stats is not None:
        with open(os.path.splitext(exr)[0] + ".json", "w", encoding="utf-8") as f:
            json.dump(stats, f, indent=2)
            f.write("\n")
    return png


class Scene:
    """A rendering description with the sections and keys of a scene file ([camera], [volume],
    [reconstruction], [transfer], [integration], [lighting]); scenes/README.md documents them.
    """

    def __init__(self) -> None:
        self._scene = _vmls.Scene()
        self._volume: Optional[_Volume] = None

    @classmethod
    def from_toml(cls, path: str | os.PathLike) -> "Scene":
        """Reads a scene file (relative paths inside it resolve from its folder)."""
        s = cls.__new__(cls)
        s._scene = _vmls.Scene.from_toml(os.fspath(path))
        s._volume = None
        return s

    def set(self, key: str, value: Any) -> None:
        """Sets one key, "table.key", as --set table.key=value does (same checks, same
        messages); lights are a list of dicts: set("lighting.lights", [{"direction": [...]}])."""
        if not isinstance(key, str):
            raise Error(f"a key is a string 'table.key', got {type(key).__name__}")
        self._scene.set(f"{key}={_toml_value(value)}")

    def get(self, key: str) -> Any:
        """The value of "table.key" as the scene file would hold it (None when unset)."""
        table, _, name = key.partition(".")
        if table not in _KEYS:
            raise Error(f"unknown table [{table}] (known tables: "
                        + ", ".join(f"[{t}]" for t in _KEYS) + ")")
        if name not in _KEYS[table]:
            raise Error(f"unknown key '{name}' in [{table}] (known keys: "
                        + ", ".join(_KEYS[table]) + ")")
        return tomllib.loads(self._scene.to_toml()).get(table, {}).get(name)

    @property
    def volume(self) -> Optional[_Volume]:
        """The samples in memory, or None when [volume] names a file (or Marschner-Lobb).
        Assigning replaces the whole [volume] section (source = "memory"; set volume.range or
        volume.translate after it)."""
        return self._volume

    @volume.setter
    def volume(self, volume: _Volume) -> None:
        if not isinstance(volume, _Volume):
            raise Error("scene.volume takes a vmls.Grid, Points, Mesh or Curvilinear "
                        f"(or vmls.load(...)), got {type(volume).__name__}")
        self._scene.set_volume(volume._volume)
        self._volume = volume

    def to_toml(self, path: str | os.PathLike | None = None) -> str:
        """The scene as scene-file text (written to `path` when given). Samples in memory are
        not in it: such a file says source = "memory" and renders only from Python."""
        text = self._scene.to_toml()
        if path is not None:
            self._scene.save(os.fspath(path))
        return text

    def render(self, *, reference: bool = False, truth: bool = False,
               device: Optional[int] = None, validate: bool = False,
               progress: Optional[Callable[[str, float, float], Any]] = None
               ) -> tuple[Image, dict]:
        """Renders on the GPU (or with the CPU reference renderer) and returns the image, float32
        (height, width, 4) premultiplied RGBA, and the stats (the keys of vmls render's JSON).
        `truth` integrates with the scene's truth_step; `device` indexes vmls.devices();
        `validate` turns on the Vulkan validation layer and fails on any message; `progress`
        is called with (stage, done, total). The GIL is released while vmls works."""
        result = self._scene.render(reference=reference, truth=truth,
                                    device=-1 if device is None else int(device),
                                    validate=validate, progress=progress)
        for w in result.warnings:
            warnings.warn(w, stacklevel=2)
        image = np.asarray(result.pixels).view(Image)
        return image, json.loads(result.stats)

    def __repr__(self) -> str:
        where = self._volume._volume.summary if self._volume else self._scene.file
        return f"<vmls.Scene: {where}>"

    def __str__(self) -> str:
        return self._scene.settings_text()


# The scene files' sections and their keys, from the settings table (src/base/scene_settings).
_KEYS = dict(_vmls.settings_keys())


def load(path: str | os.PathLike, **keys: Any) -> _Volume:
    """Reads any file vmls reads, as [volume] would: a raw grid (give dims, dtype, spacing, ...),
    a data file that describes itself (.vtk, .vti, .vts, .vtr, .vtu, .vtp, .nrrd, .nhdr, .node,
    .ele, .xyzf, .txt; `array` picks the VTK array) or a PLOT3D grid (give solution = the q file).
    The scene reader picks the format from the extension (or from `solution`) unless `source` is
    given. Returns a Grid, Points, Mesh or Curvilinear, as the file's data are."""
    file = os.path.abspath(os.fspath(path))
    lines = ["[volume]"]
    keys["file"] = file
    for key, value in keys.items():
        if key == "solution":
            value = os.path.abspath(os.fspath(value))
        lines.append(f"{key} = {_toml_value(value)}")
    return _Volume._wrap(_vmls.load("\n".join(lines) + "\n"))


def _point_array(dataset: Any, array: Optional[str], what: str) -> tuple[np.ndarray, str]:
    """The point array `array` of a pyvista dataset (default: its active scalars, else the first
    point array); vectors as their magnitude, as the VTK reader does."""
    data = dataset.point_data
    names = list(data.keys())
    if array is None:
        active = getattr(dataset, "active_scalars_name", None)
        array = active if active in names else (names[0] if names else None)
    if array is None:
        raise Error(f"{what}: the dataset has no point arrays; vmls needs one value per point")
    if array not in names:
        raise Error(f"{what}: no point array '{array}' (point arrays: "
                    + (", ".join(names) if names else "none") + ")")
    values = _numeric(data[array], f"{what} array '{array}'")
    if values.ndim == 2:
        return np.linalg.norm(values.astype(np.float64), axis=1), f"|{array}|"
    return values.reshape(-1), array


def from_pyvista(dataset: Any, array: Optional[str] = None) -> _Volume:
    """A pyvista (or VTK-backed) dataset as a vmls volume, by duck typing (pyvista is not a
    dependency): ImageData -> Grid, UnstructuredGrid -> Mesh (its tetrahedra, hexahedra, voxels,
    wedges and pyramids, split into tets as the VTK readers split them; other cells are skipped
    and counted; vertices alone give Points), StructuredGrid -> Curvilinear, PolyData -> Points. `array` names the
    point array (default: the active scalars)."""
    what = f"vmls.from_pyvista({type(dataset).__name__})"
    if hasattr(dataset, "spacing") and hasattr(dataset, "dimensions"):
        direction = getattr(dataset, "direction_matrix", None)
        if direction is not None and not np.allclose(np.asarray(direction), np.eye(3)):
            raise Error(f"{what}: the image's direction matrix is not the identity; vmls grids "
                        "are axis-aligned")
        nx, ny, nz = (int(d) for d in dataset.dimensions)
        values, _ = _point_array(dataset, array, what)
        return Grid(values.reshape(nz, ny, nx), spacing=dataset.spacing, origin=dataset.origin)
    if hasattr(dataset, "celltypes"):
        values, name = _point_array(dataset, array, what)
        types = np.ascontiguousarray(dataset.celltypes, dtype=np.int64)
        offsets = np.ascontiguousarray(dataset.cell_offsets if hasattr(dataset, "cell_offsets")
                                       else dataset.offset, dtype=np.int64)
        connectivity = np.ascontiguousarray(dataset.cell_connectivity, dtype=np.int64)
        skipped = int(np.count_nonzero((types < _VTK_TETRA) | (types > _VTK_PYRAMID)))
        if skipped and np.any((types >= _VTK_TETRA) & (types <= _VTK_PYRAMID)):
            warnings.warn(f"{what}: {skipped} cells skipped: not linear solids", stacklevel=2)
        # Split as the VTK readers split them (tetra, hexahedron, voxel, wedge, pyramid).
        return _Volume._wrap(_vmls.make_cell_mesh(_points(dataset.points, f"{what} points"),
                                                  types, offsets, connectivity, values, what,
                                                  name))
    if hasattr(dataset, "dimensions") and hasattr(dataset, "points"):
        ni, nj, nk = (int(d) for d in dataset.dimensions)
        values, name = _point_array(dataset, array, what)
        xyz = np.asarray(dataset.points).reshape(nk, nj, ni, 3).transpose(2, 1, 0, 3)
        return Curvilinear(xyz, values.reshape(nk, nj, ni).transpose(2, 1, 0), value_name=name)
    if hasattr(dataset, "points") and hasattr(dataset, "point_data"):
        values, name = _point_array(dataset, array, what)
        return Points(dataset.points, values, value_name=name)
    raise Error(f"{what}: not a dataset vmls knows (ImageData, UnstructuredGrid, StructuredGrid "
                "or PolyData points)")


def devices() -> list[dict]:
    """The Vulkan devices: index, name, type, api_version, usable and the reason if not."""
    return list(_vmls.devices())
