#!/usr/bin/env python3
"""Writes the tiny binary fixtures of tests/data/bad (run from anywhere; stdlib only)."""
import math
import pathlib
import struct

bad = pathlib.Path(__file__).resolve().parent / "bad"
# 2x2x2 float32 little-endian, x fastest; sample (1, 0, 1) = index 1 + 2*(0 + 2*1) = 5 is NaN.
values = [float(i) for i in range(8)]
values[5] = math.nan
(bad / "nan_2x2x2_f32.raw").write_bytes(struct.pack("<8f", *values))
# 10 bytes, for a scene that expects 64.
(bad / "wrong_size.raw").write_bytes(bytes(range(10)))
