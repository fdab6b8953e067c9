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

def le_record(payload: bytes) -> bytes:
    return struct.pack("<i", len(payload)) + payload + struct.pack("<i", len(payload))


# Two blocks sharing the plane i = 2 (a welded interface), with IBLANK 1, 2 (wall) and -1 (fringe),
# little-endian with record markers: the block count, the dims, then per block its record(s).
blocks = [(0, 2), (2, 4)]
dims = [(hi - lo + 1, 2, 2) for lo, hi in blocks]
m_head = le_record(struct.pack("<i", 2)) + le_record(struct.pack("<6i", *[d for b in dims for d in b]))
m_xyz, m_q = m_head, m_head
for (lo, hi), (a, b, c) in zip(blocks, dims):
    pts = [(lo + i, j, k) for k in range(c) for j in range(b) for i in range(a)]
    blank = [[1, 2, -1][p % 3] for p in range(len(pts))]
    coords = [p[0] for p in pts] + [p[1] for p in pts] + [p[2] for p in pts]
    m_xyz += le_record(struct.pack(f"<{len(coords)}f", *coords) + struct.pack(f"<{len(pts)}i", *blank))
    m_q += le_record(struct.pack("<4f", 0.5, 0.0, 1e6, 0.0))
    m_q += le_record(struct.pack(f"<{5 * len(pts)}f", *[1.0 + 0.1 * (p % 5) for p in range(5 * len(pts))]))
put("plot3d", "two_blocks_iblank", m_xyz + b"#q-file#" + m_q)

put("raw", "u8_4x4x4", bytes([3, 3, 3, 0, 0]) + bytes(range(64)))
put("raw", "f32_2x2x2", bytes([1, 1, 1, 3, 1]) + struct.pack(">8f", *[0.5 * i for i in range(8)]))

# NRRD: attached files as they are; a detached header with its one data file named @DATA@ and
# the data after "\n#data#\n" (fuzz_nrrd.cpp).
nrrd_dir = repo / "tests" / "data" / "nrrd"
for f in sorted(nrrd_dir.glob("*.nrrd")):
    put("nrrd", f.name, f.read_bytes())
for f in sorted(nrrd_dir.glob("*.nhdr")):
    head = f.read_text(encoding="latin-1")
    named = [l.split(":", 1)[1].strip() for l in head.splitlines() if l.startswith("data file:")]
    if len(named) == 1 and (nrrd_dir / named[0]).is_file():
        head = head.replace("data file: " + named[0], "data file: @DATA@")
        put("nrrd", f.name, head.encode("latin-1") + b"\n#data#\n" + (nrrd_dir / named[0]).read_bytes())
    else:
        put("nrrd", f.name, head.encode("latin-1"))

for toml in sorted((repo / "scenes").glob("*.toml")) + sorted((repo / "tests").rglob("*.toml")):
    put("scene", toml.parent.name + "_" + toml.name, toml.read_bytes())

# VTK XML files VTK wrote (tests/mesh/make_vtk_xml_fixtures.py), the first byte picking the
# extension (fuzz_vtk_xml.cpp): one of each data set type and encoding, not the whole matrix.
XML_EXT = [".vti", ".vts", ".vtr", ".vtu", ".vtp"]
xml_dir = repo / "tests" / "mesh" / "data" / "vtk_xml"
for f in sorted(xml_dir.glob("*.vt?")):
    if f.name.startswith("img_") and not f.name.endswith(("_32_le.vti", "_64_be.vti")) \
            and f.name not in ("img_ascii.vti", "img_pieces.vti"):
        continue
    if f.suffix in XML_EXT:
        put("vtk_xml", f.name, bytes([XML_EXT.index(f.suffix)]) + f.read_bytes())
