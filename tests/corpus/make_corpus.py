#!/usr/bin/python3
"""Writes the shared data sets with VTK's own writers in every format and encoding vmls reads.

Usage: /usr/bin/python3 make_corpus.py SHARED_DATA OUT

Run with Debian's python3-vtk9 (VTK 9.1). Writes OUT/<group>/<file> and OUT/manifest.json: one
entry per file with its group, format, encoding, compressor, header type and byte order. Each group
has a reference: a scene of the original file (bucky.toml, bluntfin.toml, torso.toml) or the
group's first conversion where the data model has no other original (hexahedra, points).
"""

import gzip
import json
import os
import sys

import numpy as np
import vtk
from vtk.util import numpy_support

SHARED, OUT = sys.argv[1], sys.argv[2]

XML_WRITERS = {
    "vti": vtk.vtkXMLImageDataWriter,
    "vts": vtk.vtkXMLStructuredGridWriter,
    "vtr": vtk.vtkXMLRectilinearGridWriter,
    "vtu": vtk.vtkXMLUnstructuredGridWriter,
    "vtp": vtk.vtkXMLPolyDataWriter,
}

# (encoding, compressor, header type, byte order): every encoding with every compressor, and the
# 64-bit header and big-endian variants.
FULL = [("ascii", "none", "UInt32", "little")]
for enc in ("binary", "appended-raw", "appended-base64"):
    for comp in ("none", "zlib", "lz4", "lzma"):
        FULL.append((enc, comp, "UInt32", "little"))
FULL += [("binary", "zlib", "UInt64", "little"), ("appended-raw", "none", "UInt32", "big"),
         ("appended-raw", "lzma", "UInt64", "big"), ("binary", "lz4", "UInt64", "big")]
# Every encoding and every compressor once, and both variants together.
SHORT = [("ascii", "none", "UInt32", "little"), ("binary", "zlib", "UInt32", "little"),
         ("appended-raw", "lz4", "UInt32", "little"),
         ("appended-base64", "lzma", "UInt32", "little"),
         ("appended-raw", "zlib", "UInt64", "big")]

manifest = []


def add_field_data(data):
    """Data-set-level field data as ParaView writes it: a time value and a name."""
    time = vtk.vtkDoubleArray()
    time.SetName("TimeValue")
    time.InsertNextValue(0.25)
    name = vtk.vtkStringArray()
    name.SetName("Description")
    name.InsertNextValue("written by make_corpus.py")
    data.GetFieldData().AddArray(time)
    data.GetFieldData().AddArray(name)


def write_xml(data, group, stem, ext, variants):
    add_field_data(data)
    os.makedirs(os.path.join(OUT, group), exist_ok=True)
    for enc, comp, header, order in variants:
        name = f"{stem}_{enc}_{comp}_{header.lower()}_{order}.{ext}"
        w = XML_WRITERS[ext]()
        w.SetFileName(os.path.join(OUT, group, name))
        w.SetInputData(data)
        if enc == "ascii":
            w.SetDataModeToAscii()
        elif enc == "binary":
            w.SetDataModeToBinary()
        else:
            w.SetDataModeToAppended()
            w.SetEncodeAppendedData(1 if enc == "appended-base64" else 0)
        {"none": w.SetCompressorTypeToNone, "zlib": w.SetCompressorTypeToZLib,
         "lz4": w.SetCompressorTypeToLZ4, "lzma": w.SetCompressorTypeToLZMA}[comp]()
        (w.SetHeaderTypeToUInt64 if header == "UInt64" else w.SetHeaderTypeToUInt32)()
        (w.SetByteOrderToBigEndian if order == "big" else w.SetByteOrderToLittleEndian)()
        if not w.Write():
            sys.exit(f"make_corpus: VTK could not write {name}")
        manifest.append(dict(group=group, file=f"{group}/{name}", format=ext, encoding=enc,
                             compressor=comp, header=header, byte_order=order, lossless=True))


def write_legacy(data, group, stem, versions=((5, 1), (4, 2)), float_data=False):
    """float_data: VTK 9.1's legacy ASCII writer prints 6 significant digits, so an ASCII copy
    of float data that needs more is lossy (the others are lossless)."""
    add_field_data(data)
    os.makedirs(os.path.join(OUT, group), exist_ok=True)
    for major, minor in versions:
        for kind in ("ascii", "binary"):
            name = f"{stem}_legacy{major}{minor}_{kind}.vtk"
            w = vtk.vtkDataSetWriter()
            w.SetFileName(os.path.join(OUT, group, name))
            w.SetInputData(data)
            w.SetFileVersion(major * 10 + minor)
            (w.SetFileTypeToASCII if kind == "ascii" else w.SetFileTypeToBinary)()
            if not w.Write():
                sys.exit(f"make_corpus: VTK could not write {name}")
            manifest.append(dict(group=group, file=f"{group}/{name}",
                                 format=f"vtk {major}.{minor}", encoding=kind, compressor="none",
                                 header="-", byte_order="big" if kind == "binary" else "-",
                                 lossless=not (float_data and kind == "ascii")))


def point_array(values, name):
    a = numpy_support.numpy_to_vtk(np.ascontiguousarray(values), deep=1)
    a.SetName(name)
    return a


# The bucky ball, 32^3 uint8, origin 0, spacing 1, as bucky.toml reads it.
bucky = np.fromfile(os.path.join(SHARED, "bucky_32", "Bucky.raw"), dtype=np.uint8)
image = vtk.vtkImageData()
image.SetDimensions(32, 32, 32)
image.SetOrigin(0, 0, 0)
image.SetSpacing(1, 1, 1)
image.GetPointData().SetScalars(point_array(bucky, "density"))
write_legacy(image, "grid", "bucky", versions=((5, 1),))
write_xml(image, "grid", "bucky", "vti", FULL)

# NRRD has no VTK writer: the header is text, written here as 3D Slicer writes one.
for encoding, header_name, data_name in (("raw", "bucky_raw.nrrd", None),
                                         ("gzip", "bucky_gzip.nrrd", None),
                                         ("gzip", "bucky_detached.nhdr", "bucky_detached.raw.gz"),
                                         ("raw", "bucky_big.nhdr", "bucky_big.raw")):
    header = ("NRRD0004\n# written by make_corpus.py\ntype: uint16\ndimension: 3\n"
              "space: left-posterior-superior\nsizes: 32 32 32\n"
              "space directions: (1,0,0) (0,1,0) (0,0,1)\nkinds: domain domain domain\n"
              f"endian: {'big' if 'big' in header_name else 'little'}\nencoding: {encoding}\n"
              "space origin: (0,0,0)\n")
    values = bucky.astype(">u2" if "big" in header_name else "<u2").tobytes()
    if encoding == "gzip":
        values = gzip.compress(values)
    with open(os.path.join(OUT, "grid", header_name), "wb") as f:
        if data_name:
            f.write((header + f"data file: {data_name}\n").encode())
            with open(os.path.join(OUT, "grid", data_name), "wb") as d:
                d.write(values)
        else:
            f.write((header + "\n").encode() + values)
    manifest.append(dict(group="grid", file=f"grid/{header_name}", format="nrrd",
                         encoding=encoding + (", detached" if data_name else ""),
                         compressor="gzip" if encoding == "gzip" else "none", header="-",
                         byte_order="big" if "big" in header_name else "little", lossless=True))

# The same grid's points as a rectilinear grid (a curvilinear grid to vmls).
rect = vtk.vtkRectilinearGrid()
rect.SetDimensions(32, 32, 32)
axis = numpy_support.numpy_to_vtk(np.arange(32, dtype=np.float32), deep=1)
rect.SetXCoordinates(axis)
rect.SetYCoordinates(axis)
rect.SetZCoordinates(axis)
rect.GetPointData().SetScalars(point_array(bucky, "density"))
write_legacy(rect, "rectilinear", "bucky", versions=((5, 1),))
write_xml(rect, "rectilinear", "bucky", "vtr", SHORT)

# The bucky grid as 31^3 = 29,791 hexahedra (the usual CFD cell) and as voxels.
ids = np.arange(32 ** 3).reshape(32, 32, 32)  # [k, j, i]
c = ids[:-1, :-1, :-1].ravel()
dx, dy, dz = 1, 32, 32 * 32
hexes = np.stack([c, c + dx, c + dx + dy, c + dy, c + dz, c + dx + dz, c + dx + dy + dz,
                  c + dy + dz], axis=1)
voxels = hexes[:, [0, 1, 3, 2, 4, 5, 7, 6]]
pts = vtk.vtkPoints()
pts.SetDataTypeToFloat()
k, j, i = np.meshgrid(np.arange(32), np.arange(32), np.arange(32), indexing="ij")
pts.SetData(numpy_support.numpy_to_vtk(
    np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1).astype(np.float32), deep=1))


def unstructured(cells, cell_type):
    grid = vtk.vtkUnstructuredGrid()
    grid.SetPoints(pts)
    arr = vtk.vtkCellArray()
    arr.SetData(numpy_support.numpy_to_vtkIdTypeArray(
        np.arange(0, cells.size + 1, cells.shape[1], dtype=np.int64), deep=1),
        numpy_support.numpy_to_vtkIdTypeArray(cells.ravel().astype(np.int64), deep=1))
    grid.SetCells(cell_type, arr)
    grid.GetPointData().SetScalars(point_array(bucky, "density"))
    return grid


hexgrid = unstructured(hexes, vtk.VTK_HEXAHEDRON)
write_legacy(hexgrid, "hexahedra", "bucky_hex")
write_xml(hexgrid, "hexahedra", "bucky_hex", "vtu", SHORT)
write_legacy(unstructured(voxels, vtk.VTK_VOXEL), "hexahedra", "bucky_voxel", versions=((5, 1),))

# The blunt fin as VTK's own PLOT3D reader sees it: a structured grid with its density.
p3d = vtk.vtkMultiBlockPLOT3DReader()
p3d.SetXYZFileName(os.path.join(SHARED, "bluntfin_plot3d", "bluntfinxyz.bin"))
p3d.SetQFileName(os.path.join(SHARED, "bluntfin_plot3d", "bluntfinq.bin"))
p3d.SetScalarFunctionNumber(100)  # density
p3d.Update()
fin = p3d.GetOutput().GetBlock(0)
sgrid = vtk.vtkStructuredGrid()
sgrid.SetDimensions(fin.GetDimensions())
sgrid.SetPoints(fin.GetPoints())
sgrid.GetPointData().SetScalars(point_array(
    numpy_support.vtk_to_numpy(fin.GetPointData().GetArray("Density")), "density"))
write_legacy(sgrid, "curvilinear", "bluntfin", versions=((5, 1),), float_data=True)
write_xml(sgrid, "curvilinear", "bluntfin", "vts", SHORT)

# The Utah torso: VTK reads the shared legacy file and writes it again.
reader = vtk.vtkUnstructuredGridReader()
reader.SetFileName(os.path.join(SHARED, "utah_torso_tet", "utahtorso_lowres_voltage_tets.vtk"))
reader.ReadAllScalarsOn()
reader.Update()
torso = reader.GetOutput()
write_legacy(torso, "tets", "torso")
write_xml(torso, "tets", "torso", "vtu", FULL)

# The torso's vertices alone: scattered points, as polydata of vertices and as a .vtu of vertex
# cells; the reference is an x y z f table of the same numbers.
verts = vtk.vtkVertexGlyphFilter()
verts.SetInputData(torso)
verts.Update()
cloud = verts.GetOutput()
write_legacy(cloud, "points", "torso_points", versions=((5, 1),))
write_xml(cloud, "points", "torso_points", "vtp", SHORT)
vertex_grid = vtk.vtkUnstructuredGrid()
vertex_grid.SetPoints(torso.GetPoints())
vertex_grid.SetCells(vtk.VTK_VERTEX, cloud.GetVerts())
vertex_grid.GetPointData().ShallowCopy(torso.GetPointData())
write_xml(vertex_grid, "points", "torso_vertices", "vtu", SHORT[:2])
xyz = numpy_support.vtk_to_numpy(torso.GetPoints().GetData()).astype(np.float64)
volt = numpy_support.vtk_to_numpy(torso.GetPointData().GetArray("voltage")).astype(np.float64)
with open(os.path.join(OUT, "points", "torso_points.xyzf"), "w") as f:
    f.write("# the Utah torso's vertices and voltage, written by make_corpus.py\n")
    for p, v in zip(xyz, volt):
        f.write(f"{p[0]!r} {p[1]!r} {p[2]!r} {v!r}\n")

with open(os.path.join(OUT, "manifest.json"), "w") as f:
    json.dump(manifest, f, indent=1)
print(f"make_corpus: {len(manifest)} files in {OUT} (VTK {vtk.vtkVersion.GetVTKVersion()})")
