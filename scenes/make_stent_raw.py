#!/usr/bin/python3
"""Derives the raw volume of scenes/stent.toml from ../shared/data/stent_ct/stent.npz.

stent.npz is a ZIP holding one NumPy .npy member (int16 little-endian, shape (256, 128, 128), C
order, so x fastest): its data start after the .npy header. This writes those bytes unchanged to
out/data/stent_128x128x256_i16le.raw (8 MiB, not committed). Standard library only.
Usage: scenes/make_stent_raw.py [--data ../shared/data] [--out out/data]
"""
import argparse
import ast
import pathlib
import struct
import sys
import zipfile

ROOT = pathlib.Path(__file__).resolve().parent.parent


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", default=str(ROOT.parent / "shared" / "data"))
    p.add_argument("--out", default=str(ROOT / "out" / "data"))
    args = p.parse_args()
    src = pathlib.Path(args.data) / "stent_ct" / "stent.npz"
    try:
        npy = zipfile.ZipFile(src).read("arr_0.npy")
    except (OSError, KeyError, zipfile.BadZipFile) as e:
        sys.exit(f"{src}: cannot read arr_0.npy: {e}")
    if npy[:6] != b"\x93NUMPY":
        sys.exit(f"{src}: arr_0.npy is not a NumPy .npy file")
    header_len = struct.unpack("<H", npy[8:10])[0]
    header = ast.literal_eval(npy[10:10 + header_len].decode("latin1"))
    if header["descr"] != "<i2" or header["fortran_order"] or tuple(header["shape"]) != (256, 128, 128):
        sys.exit(f"{src}: unexpected array {header}, expected <i2 (256, 128, 128) in C order")
    data = npy[10 + header_len:]
    if len(data) != 256 * 128 * 128 * 2:
        sys.exit(f"{src}: {len(data)} data bytes, expected {256 * 128 * 128 * 2}")
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    dst = out / "stent_128x128x256_i16le.raw"
    dst.write_bytes(data)
    print(f"wrote {dst} (128 x 128 x 256 int16 little-endian)")


if __name__ == "__main__":
    main()
