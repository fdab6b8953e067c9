#!/usr/bin/python3
"""Makes the volume of bench/stent_large.toml: the stent CT upsampled past one texel buffer.

Reads out/data/stent_128x128x256_i16le.raw (made by scenes/make_stent_raw.py), resamples it
trilinearly to 512 x 512 x 640 samples over the same box and maps 0 .. 2000 to 0 .. 255, and
writes out/data/stent_512x512x640_u8.raw (160 MiB; 640 MiB as the renderer's 32-bit floats, more
than one 128 MiB binding or 2^27-element texel buffer holds). Needs numpy.
Usage: bench/make_large_stent.py [--out out/data]
"""
import argparse
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
SRC_DIMS = (128, 128, 256)  # x, y, z
DST_DIMS = (512, 512, 640)


def resample_axis(a, axis, n):
    """Linear resampling of `a` along `axis` to n samples with the same end points."""
    m = a.shape[axis]
    pos = np.linspace(0.0, m - 1.0, n)
    i0 = np.minimum(np.floor(pos).astype(np.int64), m - 2)
    f = (pos - i0).astype(np.float32)
    shape = [1] * a.ndim
    shape[axis] = n
    f = f.reshape(shape)
    return np.take(a, i0, axis=axis) * (1.0 - f) + np.take(a, i0 + 1, axis=axis) * f


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=str(ROOT / "out" / "data"))
    args = p.parse_args()
    out = pathlib.Path(args.out)
    src = out / "stent_128x128x256_i16le.raw"
    try:
        raw = np.fromfile(src, dtype="<i2")
    except OSError as e:
        sys.exit(f"{src}: {e}; run scenes/make_stent_raw.py first")
    if raw.size != SRC_DIMS[0] * SRC_DIMS[1] * SRC_DIMS[2]:
        sys.exit(f"{src}: {raw.size} samples, expected {SRC_DIMS[0] * SRC_DIMS[1] * SRC_DIMS[2]}")
    a = raw.reshape(SRC_DIMS[2], SRC_DIMS[1], SRC_DIMS[0]).astype(np.float32)  # z, y, x
    for axis, n in ((2, DST_DIMS[0]), (1, DST_DIMS[1]), (0, DST_DIMS[2])):
        a = resample_axis(a, axis, n)
        print(f"resampled axis {'zyx'[axis]} to {n}", flush=True)
    u8 = np.clip(np.rint(a * (255.0 / 2000.0)), 0, 255).astype(np.uint8)
    dst = out / "stent_512x512x640_u8.raw"
    u8.tofile(dst)
    print(f"wrote {dst} ({DST_DIMS[0]} x {DST_DIMS[1]} x {DST_DIMS[2]} u8, {u8.nbytes} bytes)")


if __name__ == "__main__":
    main()
