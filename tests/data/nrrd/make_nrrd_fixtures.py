#!/usr/bin/env python3
"""Writes the NRRD fixtures of tests/io/test_nrrd.cpp into this folder: files written by pynrrd
(a writer no one here made) and hand-written headers for the forms it does not write. The test
reads the committed files, not this script. Run: .venv/bin/python tests/data/nrrd/make_nrrd_fixtures.py
(needs `pip install pynrrd` in that environment)."""

import bz2
import gzip
import math
import pathlib
import struct

import nrrd
import numpy as np

here = pathlib.Path(__file__).resolve().parent
NX, NY, NZ = 4, 3, 2


def linear(dtype) -> np.ndarray:
    """f(i, j, k) = 1 + i + 10 j + 100 k, indexed [i, j, k] (x fastest on disk, 'F' order)."""
    i, j, k = np.meshgrid(np.arange(NX), np.arange(NY), np.arange(NZ), indexing="ij")
    return (1 + i + 10 * j + 100 * k).astype(dtype)


def write(name: str, data: np.ndarray, header: dict, **kw) -> None:
    nrrd.write(str(here / name), data, header, **kw)


def text(name: str, content: str | bytes) -> None:
    blob = content.encode("latin-1") if isinstance(content, str) else content
    (here / name).write_bytes(blob)


# Every scalar type, raw, in both byte orders where a type has bytes to order.
for dtype in ["i1", "u1", "<i2", ">i2", "<u2", ">u2", "<i4", ">i4", "<u4", "<i8", ">u8",
              "<f4", ">f4", "<f8", ">f8"]:
    tag = dtype.replace("<", "le_").replace(">", "be_")
    write(f"linear_{tag}.nrrd", linear(np.dtype(dtype)), {"encoding": "raw"})

# Spacing and origin from spacings and axis mins.
write("spacings.nrrd", linear("<f4"), {"encoding": "raw", "spacings": [0.5, 2.0, 3.0],
                                       "axis mins": [1.0, 2.0, 3.0]})
# A 3D Slicer style header: LPS space, diagonal space directions, space origin, gzip.
write("slicer.nrrd", linear("<i2"), {
    "encoding": "gzip", "space": "left-posterior-superior",
    "space directions": np.diag([0.5, 0.5, 1.2]), "kinds": ["domain"] * 3,
    "space origin": [-10.0, 20.5, 3.0]})
# Negative directions on x and z: the reader flips those axes and keeps world positions.
write("flipped.nrrd", linear("<f4"), {
    "encoding": "raw", "space": "right-anterior-superior",
    "space directions": np.diag([-0.5, 1.0, -2.0]), "space origin": [10.0, 20.0, 30.0]})
# Detached headers with raw and gzip data files.
write("detached_raw.nhdr", linear(">u2"), {"encoding": "raw", "spacings": [1.0, 1.0, 2.0]},
      detached_header=True)
write("detached_gz.nhdr", linear("<f8"), {"encoding": "gzip"}, detached_header=True)
write("text.nrrd", linear("<f4"), {"encoding": "ascii"})
write("bzip2.nrrd", linear("<i4"), {"encoding": "bzip2"})
# A field of 3-vectors: magnitude (3 f, 4 f, 0) = 5 f.
vec = np.zeros((3, NX, NY, NZ), dtype="<f4")
vec[0], vec[1] = 3 * linear("<f4"), 4 * linear("<f4")
write("vector.nrrd", vec, {"encoding": "raw", "kinds": ["vector", "domain", "domain", "domain"],
                           "space": "RAS", "space directions": np.vstack([np.full(3, np.nan), np.eye(3)])})

values = linear("<f4").flatten(order="F")
raw = struct.pack(f"<{values.size}f", *values)
slab = NX * NY * 4
# Hand-written forms: the oldest magic with comments, key:=value pairs and text with commas.
text("old_magic.nrrd", "NRRD0001\n# a comment\ncontent: linear\ntype: float\ndimension: 3\n"
     "sizes: 4 3 2\nencoding: text\nmy key:=my: value\n\n"
     + ", ".join(f"{v:g}" for v in values) + "\n")
text("slice0.raw", raw[:slab])
text("slice1.raw", raw[slab:])
text("list.nhdr", "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nendian: little\n"
     "encoding: raw\ndata file: LIST\nslice0.raw\nslice1.raw\n")
text("printf.nhdr", "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nendian: little\n"
     "encoding: raw\ndata file: slice%d.raw 0 1 1 2\n")
text("tail.dat", b"a header of some other tool\n" + bytes(range(7)) + raw)
text("byte_skip_end.nhdr", "NRRD0005\ntype: float\ndimension: 3\nsizes: 4 3 2\n"
     "endian: little\nencoding: raw\ndata file: tail.dat\nbyte skip: -1\n")
text("line_skip.nhdr", "NRRD0005\ntype: float\ndimension: 3\nsizes: 4 3 2\nendian: little\n"
     "encoding: raw\ndata file: tail.dat\nline skip: 1\nbyte skip: 7\n")

# Bad input, one problem each.
base = "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: raw\n"
text("bad_truncated.nrrd", base + "\n" + raw[: len(raw) - 5].decode("latin-1"))
text("bad_missing_data.nhdr", base + "data file: nowhere.raw\n")
gz = bytearray(gzip.compress(raw, mtime=0))
gz[12:20] = b"\xff" * 8  # the deflate blocks, past the 10-byte gzip header
text("bad_gzip.nrrd", base.replace("raw\n", "gzip\n").encode() + b"\n" + bytes(gz))
for field in ["sizes", "type", "encoding"]:
    lines = [l for l in base.splitlines() if not l.startswith(field + ":")]
    text(f"bad_no_{field}.nrrd", "\n".join(lines) + "\n\n" + raw.decode("latin-1"))
text("bad_sizes_overflow.nrrd", base.replace("4 3 2", "4294967296 1 1") + "\n")
text("bad_size_zero.nrrd", base.replace("4 3 2", "4 0 2") + "\n")
text("bad_dimension.nrrd", base.replace("dimension: 3", "dimension: 2").replace("4 3 2", "4 6")
     + "\n" + raw.decode("latin-1"))
text("bad_rotated.nrrd", base + "space: RAS\nspace directions: (0.5,0.5,0) (-0.5,0.5,0) (0,0,1)\n\n"
     + raw.decode("latin-1"))
nan = values.copy()
nan[1 + NX * (2 + NY * 1)] = math.nan  # sample (1, 2, 1)
text("bad_nan.nrrd", base.encode() + b"\n" + struct.pack(f"<{nan.size}f", *nan))
text("bad_encoding.nrrd", base.replace("encoding: raw", "encoding: lz77") + "\n")
text("bad_bzip2.nrrd", base.replace("raw\n", "bzip2\n").encode() + b"\n"
     + bz2.compress(raw)[:40])
