#!/usr/bin/env python3
"""Seeds of the fuzz targets, one folder per target, from the project's scenes and test data and
the shared data sets (small files only; inputs in the targets' framing: a leading byte picks the
mesh reader, separators join two-file formats). Usage: make_seeds.py REPO OUT_DIR"""

import pathlib
import struct
import sys

repo = pathlib.Path(sys.argv[1]).resolve()
out = pathlib.Path(sys.argv[2])
data = repo.parent / "shared" / "data"
LIMIT = 64 * 1024  # larger files make slow inputs; their heads still seed the structure


def put(target: str, name: str, blob: bytes) -> None:
    d = out / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(blob[:LIMIT])


for vtk in sorted(data.glob("small_tet_meshes/*.vtk")) + sorted((repo / "tests").rglob("*.vtk")):
    put("mesh", "vtk_" + vtk.name, b"\x00" + vtk.read_bytes())
put("mesh", "tetgen", b"\x01" + b"4 3 1 0\n0 0 0 0 1\n1 1 0 0 2\n2 0 1 0 3\n3 0 0 1 4\n"
    + b"\n#ele\n" + b"1 4 0\n0 0 1 2 3\n")
put("mesh", "tetgen_one_based", b"\x01" + b"4 3 1 0\n1 0 0 0 1\n2 1 0 0 2\n3 0 1 0 3\n4 0 0 1 4\n"
    + b"\n#ele\n" + b"# one-based\n1 4 0\n1 1 2 3 4\n")
put("mesh", "structured_points", b"\x00# vtk DataFile Version 2.0\ng\nASCII\nDATASET STRUCTURED_POINTS\n"
    b"DIMENSIONS 2 2 2\nSPACING 1 1 2\nORIGIN 0 0 0\nFIELD FieldData 1\nTimeValue 1 1 double\n0.5\n"
    b"POINT_DATA 8\nSCALARS f float 1\nLOOKUP_TABLE default\n0 1 2 3 4 5 6 7\n")
put("mesh", "rectilinear", b"\x00# vtk DataFile Version 3.0\nr\nASCII\nDATASET RECTILINEAR_GRID\n"
    b"DIMENSIONS 2 2 1\nX_COORDINATES 2 float\n0 1\nY_COORDINATES 2 float\n0 3\n"
    b"Z_COORDINATES 1 float\n0\nPOINT_DATA 4\nCOLOR_SCALARS c 1\n0 0.5 1 0.25\n")
put("mesh", "polydata", b"\x00# vtk DataFile Version 5.1\np\nASCII\nDATASET POLYDATA\n"
    b"POINTS 3 float\n0 0 0 1 0 0 0 1 0\nVERTICES 4 3\nOFFSETS vtktypeint64\n0 1 2 3\n"
    b"CONNECTIVITY vtktypeint64\n0 1 2\nPOINT_DATA 3\nSCALARS f double\nLOOKUP_TABLE default\n1 2 3\n")
put("mesh", "xyzf", b"\x02" + b"# points\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n0.5 0.5 0.5 5\n")

# A small PLOT3D pair: 3x3x2, big-endian float32, whole grid, no record markers, then with them.
ni, nj, nk = 3, 3, 2
n = ni * nj * nk
xyz = [float(i % ni) for i in range(n)] + [float((i // ni) % nj) for i in range(n)] + \
      [float(i // (ni * nj)) for i in range(n)]
q = [1.0, 0.0, 1000.0, 0.0] + [1.0 + 0.1 * (i % 7) for i in range(5 * n)]
head = struct.pack(">3i", ni, nj, nk)
x_bytes = head + struct.pack(f">{len(xyz)}f", *xyz)
q_bytes = head + struct.pack(f">{len(q)}f", *q)
put("plot3d", "small_be", x_bytes + b"#q-file#" + q_bytes)


def record(payload: bytes) -> bytes:
    return struct.pack(">i", len(payload)) + payload + struct.pack(">i", len(payload))


put("plot3d", "small_records", record(head) + record(x_bytes[12:]) + b"#q-file#" + record(head)
    + record(q_bytes[12:28]) + record(q_bytes[28:]))

put("raw", "u8_4x4x4", bytes([3, 3, 3, 0, 0]) + bytes(range(64)))
put("raw", "f32_2x2x2", bytes([1, 1, 1, 3, 1]) + struct.pack(">8f", *[0.5 * i for i in range(8)]))

for toml in sorted((repo / "scenes").glob("*.toml")) + sorted((repo / "tests").rglob("*.toml")):
    put("scene", toml.parent.name + "_" + toml.name, toml.read_bytes())
