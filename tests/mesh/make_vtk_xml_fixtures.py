#!/usr/bin/env python3
"""Writes the VTK XML fixtures of tests/mesh/test_vtk_xml.cpp with VTK's own writers (pip vtk 9),
into tests/mesh/data/vtk_xml/. Every file is small (a few KB). Usage, from the repository:
    .venv/bin/python tests/mesh/make_vtk_xml_fixtures.py [OUT_DIR]

Fields: f = x + 2y + 3z at every point (exact in float), so a test can check each value from the
point's position. The image carries one array per numeric type (Int8 .. Float64) with
g = i + 2j + 3k of the point's index in its piece (minus 8 for the signed types), a vector v = (x,
y, z) and a Float64 array 'inexact' = 0.1 g that float cannot hold exactly.
"""

import pathlib
import re
import sys

import numpy as np
import vtk
from vtk.util import numpy_support as ns

out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else \
    pathlib.Path(__file__).resolve().parent / "data" / "vtk_xml"
out.mkdir(parents=True, exist_ok=True)

TYPES = {"Int8": np.int8, "UInt8": np.uint8, "Int16": np.int16, "UInt16": np.uint16,
         "Int32": np.int32, "UInt32": np.uint32, "Int64": np.int64, "UInt64": np.uint64,
         "Float32": np.float32, "Float64": np.float64}


def add(data, name, values, scalars=False):
    a = ns.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
    a.SetName(name)
    if scalars:
        data.GetPointData().SetScalars(a)
    else:
        data.GetPointData().AddArray(a)


def linear(p):
    return p[:, 0] + 2 * p[:, 1] + 3 * p[:, 2]


def write(writer, data, name, mode="ascii", compressor="none", header=32, big=False,
          encode=False, pieces=1):
    writer.SetInputData(data)
    {"ascii": writer.SetDataModeToAscii, "binary": writer.SetDataModeToBinary,
     "appended": writer.SetDataModeToAppended}[mode]()
    writer.SetEncodeAppendedData(encode)
    {"none": writer.SetCompressorTypeToNone, "zlib": writer.SetCompressorTypeToZLib,
     "lz4": writer.SetCompressorTypeToLZ4, "lzma": writer.SetCompressorTypeToLZMA}[compressor]()
    writer.SetHeaderTypeToUInt64() if header == 64 else writer.SetHeaderTypeToUInt32()
    writer.SetByteOrderToBigEndian() if big else writer.SetByteOrderToLittleEndian()
    writer.SetNumberOfPieces(pieces)
    writer.SetFileName(str(out / name))
    if not writer.Write():
        sys.exit(f"VTK could not write {name}")


# The image: 5 x 4 x 3 points, extent starting at (2, 0, 1), so the data origin moves.
img = vtk.vtkImageData()
img.SetExtent(2, 6, 0, 3, 1, 3)
img.SetOrigin(-1.0, 0.5, 2.0)
img.SetSpacing(0.5, 1.0, 0.25)
n = img.GetNumberOfPoints()
pts = np.array([img.GetPoint(i) for i in range(n)])
idx = np.array([(i, j, k) for k in range(3) for j in range(4) for i in range(5)])
g = idx[:, 0] + 2 * idx[:, 1] + 3 * idx[:, 2]
add(img, "f", linear(pts).astype(np.float32), scalars=True)
for name, t in TYPES.items():
    add(img, name, (g - 8 if np.issubdtype(t, np.signedinteger) else g).astype(t))
add(img, "v", pts.astype(np.float32))
add(img, "inexact", 0.1 * g)

write(vtk.vtkXMLImageDataWriter(), img, "img_ascii.vti")
for mode, encode in (("binary", False), ("raw", False), ("b64", True)):
    for comp in ("none", "zlib", "lz4", "lzma"):
        for header in (32, 64):
            for order, big in (("le", False), ("be", True)):
                write(vtk.vtkXMLImageDataWriter(), img, f"img_{mode}_{comp}_{header}_{order}.vti",
                      "binary" if mode == "binary" else "appended", comp, header, big, encode)


PIECE = re.compile(r"(\s*<Piece.*?</Piece>)", re.S)


def spliced(writer_type, parts, name, whole=None, **options):
    """One file of several pieces: each part written by VTK on its own (inline data), then their
    <Piece> elements put into the first file, with the whole extent when there is one."""
    texts = []
    for part in parts:
        write(writer_type(), part, "part.tmp", **options)
        texts.append((out / "part.tmp").read_text())
    (out / "part.tmp").unlink()
    first = PIECE.search(texts[0]).group(1)
    text = texts[0].replace(first, "".join(PIECE.search(t).group(1) for t in texts))
    if whole:
        text = re.sub(r'WholeExtent="[^"]*"', f'WholeExtent="{whole}"', text, count=1)
    (out / name).write_text(text)


def voi(data, extract, extent):
    e = extract()
    e.SetInputData(data)
    e.SetVOI(*extent)
    e.Update()
    return e.GetOutput()


# The same image as two pieces of one file that share the plane x = 4 between them (as VTK's
# pieces do).
spliced(vtk.vtkXMLImageDataWriter,
        [voi(img, vtk.vtkExtractVOI, (2, 4, 0, 3, 1, 3)), voi(img, vtk.vtkExtractVOI, (4, 6, 0, 3, 1, 3))],
        "img_pieces.vti", "2 6 0 3 1 3", mode="binary", compressor="zlib")

rotated = vtk.vtkImageData()
rotated.DeepCopy(img)
rotated.SetDirectionMatrix(0, -1, 0, 1, 0, 0, 0, 0, 1)
write(vtk.vtkXMLImageDataWriter(), rotated, "img_rotated.vti", "binary")

nan_img = vtk.vtkImageData()
nan_img.SetDimensions(2, 2, 2)
nan_vals = np.arange(8, dtype=np.float32)
nan_vals[5] = np.nan
add(nan_img, "f", nan_vals, scalars=True)
write(vtk.vtkXMLImageDataWriter(), nan_img, "img_nan.vti", "binary", "zlib")

# A curvilinear grid, 4 x 3 x 2 points, sheared.
sg = vtk.vtkStructuredGrid()
sg.SetDimensions(4, 3, 2)
sp = np.array([(i + 0.5 * j, j, k + 0.25 * i) for k in range(2) for j in range(3) for i in range(4)])
p = vtk.vtkPoints()
p.SetData(ns.numpy_to_vtk(sp.astype(np.float32), deep=True))
sg.SetPoints(p)
add(sg, "f", linear(sp), scalars=True)
write(vtk.vtkXMLStructuredGridWriter(), sg, "sgrid_ascii.vts")
write(vtk.vtkXMLStructuredGridWriter(), sg, "sgrid_binary_zlib.vts", "binary", "zlib")
spliced(vtk.vtkXMLStructuredGridWriter,
        [voi(sg, vtk.vtkExtractGrid, (0, 3, 0, 1, 0, 1)), voi(sg, vtk.vtkExtractGrid, (0, 3, 1, 2, 0, 1))],
        "sgrid_pieces_lz4.vts", "0 3 0 2 0 1", mode="binary", compressor="lz4")

# A rectilinear grid with uneven coordinates.
rg = vtk.vtkRectilinearGrid()
rg.SetDimensions(4, 3, 2)
xs, ys, zs = [0.0, 1.0, 3.0, 6.0], [0.0, 2.0, 3.0], [-1.0, 1.0]
coordinates = []
for axis, values in zip("xyz", (xs, ys, zs)):
    c = ns.numpy_to_vtk(np.array(values), deep=True)
    c.SetName(axis)  # unnamed, VTK would name it by its address, and the file would vary
    coordinates.append(c)
rg.SetXCoordinates(coordinates[0])
rg.SetYCoordinates(coordinates[1])
rg.SetZCoordinates(coordinates[2])
rp = np.array([(x, y, z) for z in zs for y in ys for x in xs])
add(rg, "f", linear(rp).astype(np.float32), scalars=True)
write(vtk.vtkXMLRectilinearGridWriter(), rg, "rgrid_ascii.vtr")
write(vtk.vtkXMLRectilinearGridWriter(), rg, "rgrid_b64_lzma_64_be.vtr", "appended", "lzma", 64,
      True, True)

# Mixed linear cells sharing faces: a hexahedron, a wedge on its top, a pyramid on its +x side,
# a tet on a triangle of the pyramid, a voxel on its -x side, and a vertex cell.
mp = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1),
               (0, 1, 1), (0.5, 0, 1.5), (0.5, 1, 1.5), (1.5, 0.5, 0.5), (1.5, 0.5, -0.5),
               (-1, 0, 0), (-1, 1, 0), (-1, 0, 1), (-1, 1, 1)], dtype=float)
cells = [(vtk.VTK_HEXAHEDRON, (0, 1, 2, 3, 4, 5, 6, 7)), (vtk.VTK_WEDGE, (4, 5, 8, 7, 6, 9)),
         (vtk.VTK_PYRAMID, (1, 2, 6, 5, 10)), (vtk.VTK_TETRA, (1, 2, 10, 11)),
         (vtk.VTK_VOXEL, (12, 0, 13, 3, 14, 4, 15, 7)), (vtk.VTK_VERTEX, (11,))]


def unstructured(points, cell_list):
    ug = vtk.vtkUnstructuredGrid()
    q = vtk.vtkPoints()
    q.SetData(ns.numpy_to_vtk(points.astype(np.float64), deep=True))
    ug.SetPoints(q)
    for t, ids in cell_list:
        ug.InsertNextCell(t, len(ids), ids)
    return ug


ug = unstructured(mp, cells)
add(ug, "f", linear(mp), scalars=True)
add(ug, "v", mp.astype(np.float32))
write(vtk.vtkXMLUnstructuredGridWriter(), ug, "mixed_ascii.vtu")
write(vtk.vtkXMLUnstructuredGridWriter(), ug, "mixed_binary_zlib.vtu", "binary", "zlib")
write(vtk.vtkXMLUnstructuredGridWriter(), ug, "mixed_raw_lzma_64_be.vtu", "appended", "lzma", 64,
      True)

nan_ug = unstructured(np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], dtype=float),
                      [(vtk.VTK_TETRA, (0, 1, 2, 3))])
add(nan_ug, "f", np.array([0.0, 1.0, np.nan, 3.0]), scalars=True)
write(vtk.vtkXMLUnstructuredGridWriter(), nan_ug, "tet_nan.vtu", "binary")

# Scattered points: a small cloud as vertex cells (.vtu), without cells, and as polydata.
rng = np.random.default_rng(16)
cloud = np.round(rng.uniform(-1, 1, (12, 3)) * 64) / 64
vg = unstructured(cloud, [(vtk.VTK_VERTEX, (i,)) for i in range(len(cloud))])
add(vg, "v", cloud.astype(np.float32))  # only a vector: the values are its magnitude
write(vtk.vtkXMLUnstructuredGridWriter(), vg, "cloud_vertices.vtu", "appended", "zlib")
ng = unstructured(cloud, [])
add(ng, "f", linear(cloud), scalars=True)
write(vtk.vtkXMLUnstructuredGridWriter(), ng, "cloud_nocells.vtu", "binary", "lz4")

pd = vtk.vtkPolyData()
q = vtk.vtkPoints()
q.SetData(ns.numpy_to_vtk(cloud, deep=True))
pd.SetPoints(q)
verts = vtk.vtkCellArray()
for i in range(len(cloud)):
    verts.InsertNextCell(1, [i])
pd.SetVerts(verts)
add(pd, "v", cloud.astype(np.float32))
add(pd, "w", linear(cloud))  # no active scalars: the first one-component array, w
write(vtk.vtkXMLPolyDataWriter(), pd, "cloud.vtp", "appended", "none", 64, True, True)

# Two pieces in one .vtu: the cloud's halves.
halves = []
for part in (cloud[:5], cloud[5:]):
    h = unstructured(part, [(vtk.VTK_VERTEX, (i,)) for i in range(len(part))])
    add(h, "f", linear(part), scalars=True)
    halves.append(h)
spliced(vtk.vtkXMLUnstructuredGridWriter, halves, "cloud_pieces.vtu")

sizes = sorted((f.stat().st_size, f.name) for f in out.iterdir())
print(f"{len(sizes)} files in {out}, {sum(s for s, _ in sizes)} bytes, largest {sizes[-1]}")
