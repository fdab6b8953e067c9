#!/usr/bin/env python3
"""Memory figures of the Python module: a C-contiguous float32 grid is borrowed (no host copy, the
renderer uploads from the array's buffer), a float64 one converted once.
Run: PYTHONPATH=build/python python3 bench/python_memory.py"""

import numpy as np

import vmls


def rss_mib() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS"):
                return int(line.split()[1]) / 1024
    return float("nan")


def main() -> None:
    n = 256
    a = np.random.default_rng(0).random((n, n, n), dtype=np.float32)
    address = a.__array_interface__["data"][0]
    base = rss_mib()
    grid = vmls.Grid(a)
    print(f"float32 {a.nbytes / 2**20:.0f} MiB array: vmls.Grid adds {rss_mib() - base:.1f} MiB; "
          f"grid.samples_address == array address: {grid.samples_address == address}")
    b = a.astype(np.float64)
    base = rss_mib()
    converted = vmls.Grid(b)
    print(f"float64 array: vmls.Grid adds {rss_mib() - base:.1f} MiB (one float32 copy)")
    del converted
    scene = vmls.Scene()
    scene.volume = grid
    scene.set("camera.width", 64)
    scene.set("camera.height", 64)
    _, stats = scene.render()
    print(f"render: samples_borrowed = {stats['samples_borrowed']}, "
          f"stats samples_address == array address: {stats['samples_address'] == address}")


if __name__ == "__main__":
    main()
