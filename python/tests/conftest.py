"""Shared fixtures of the Python module's tests: the repository, the vmls command (to compare
messages and images with), a NaN-safe image error, and small scenes."""

import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import vmls

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data"


def rmse(a, b) -> float:
    """Root-mean-square difference of two images; inf when shapes differ or any value is NaN
    (a NaN must fail a comparison, never pass it)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return math.inf
    e = float(np.sqrt(np.mean((a - b) ** 2)))
    return e if math.isfinite(e) else math.inf


@pytest.fixture(scope="session")
def vmls_bin() -> str:
    path = os.environ.get("VMLS_BIN")
    if not path or not os.path.exists(path):
        pytest.fail("VMLS_BIN must name the vmls command (CTest sets it)")
    return path


def cli_error(vmls_bin: str, *args: str) -> str:
    """The message `vmls ARGS` fails with (its stderr line without the 'vmls: error: ')."""
    r = subprocess.run([vmls_bin, *args], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode != 0, f"vmls {' '.join(args)} succeeded"
    lines = [l for l in r.stderr.splitlines() if l.startswith("vmls: error: ")]
    assert lines, r.stderr
    return lines[-1][len("vmls: error: "):]


def small(scene: vmls.Scene, size: int = 48) -> vmls.Scene:
    scene.set("camera.width", size)
    scene.set("camera.height", size)
    return scene


def marschner_lobb(n: int = 41, spacing: float = 0.05, origin: float = -1.0) -> np.ndarray:
    """The Marschner-Lobb volume (f_M = 6, alpha = 0.25) as float32 (n, n, n), computed in double
    with the C library's sin and cos (math, not numpy's vectorised ones) and rounded once, as
    vmls samples it."""
    fm, alpha = 6.0, 0.25
    x = [origin + spacing * i for i in range(n)]
    out = np.empty((n, n, n), dtype=np.float32)
    for k, z in enumerate(x):
        sz = math.sin(math.pi * z / 2.0)
        for j, y in enumerate(x):
            for i, xx in enumerate(x):
                r = math.sqrt(xx * xx + y * y)
                rho = math.cos(2.0 * math.pi * fm * math.cos(math.pi * r / 2.0))
                out[k, j, i] = (1.0 - sz + alpha * (1.0 + rho)) / (2.0 * (1.0 + alpha))
    return out
