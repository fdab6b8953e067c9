"""Bad input from Python: a ValueError (vmls.Error) with the message the vmls command gives for the
same mistake, never a crash."""

import numpy as np
import pytest

import vmls
from conftest import ROOT, cli_error, small

ML = str(ROOT / "scenes" / "marschner_lobb.toml")


def message(call) -> str:
    with pytest.raises(ValueError) as e:
        call()
    assert isinstance(e.value, vmls.Error)
    return str(e.value)


def test_unknown_key_gives_the_cli_message(vmls_bin):
    scene = vmls.Scene.from_toml(ML)
    got = message(lambda: scene.set("camera.bogus", 1))
    assert got == cli_error(vmls_bin, "info", ML, "--set", "camera.bogus=1")
    assert "unknown key 'bogus' in [camera]" in got
    assert message(lambda: scene.get("camera.bogus")) == got.split(": ", 1)[1]


def test_unknown_table_and_bad_values_give_the_cli_messages(vmls_bin):
    scene = vmls.Scene.from_toml(ML)
    for key, value, text in [("cam.width", 3, "cam.width=3"),
                             ("camera.width", -5, "camera.width=-5"),
                             ("camera.width", "wide", 'camera.width="wide"'),
                             ("integration.scheme", "fast", 'integration.scheme="fast"'),
                             ("volume.spacing", [-1, 1, 1], "volume.spacing=[-1, 1, 1]")]:
        got = message(lambda: scene.set(key, value))
        assert got == cli_error(vmls_bin, "info", ML, "--set", text), key
    # A refused value leaves the scene as it was.
    assert scene.get("camera.width") == 512


def test_wrong_dtype():
    for bad in (np.zeros((4, 4, 4), dtype=np.complex64), np.full((4, 4, 4), "a"),
                np.zeros((4, 4, 4), dtype=bool)):
        assert "is not a real number type" in message(lambda: vmls.Grid(bad))
    assert "is not a real number type" in message(
        lambda: vmls.Points(np.zeros((4, 3)), np.array(["x"] * 4)))
    assert "is not an integer type" in message(
        lambda: vmls.Mesh(np.zeros((4, 3)), np.zeros((1, 4)), np.zeros(4)))


def test_wrong_shape():
    assert message(lambda: vmls.Grid(np.zeros((4, 4), np.float32))) == \
        "vmls.Grid values: expected shape (nz, ny, nx), got (4, 4)"
    assert "expected shape (n, 3)" in message(lambda: vmls.Points(np.zeros((4, 2)), np.zeros(4)))
    assert "4 points but 3 values" in message(lambda: vmls.Points(np.zeros((4, 3)), np.zeros(3)))
    assert "expected shape (m, 4)" in message(
        lambda: vmls.Mesh(np.zeros((4, 3)), np.zeros((1, 3), int), np.zeros(4)))
    assert "expected shape (3, 3, 3)" in message(
        lambda: vmls.Curvilinear(np.zeros((3, 3, 3, 3)), np.zeros((3, 3, 2))))
    # One sample along an axis: the scene reader's message for dims.
    assert message(lambda: vmls.Grid(np.zeros((4, 4, 1), np.float32))).endswith(
        "[volume] dims[0] = 1 must be >= 2: a grid needs at least two samples per axis")


def test_negative_spacing_gives_the_cli_message(vmls_bin):
    got = message(lambda: vmls.Grid(np.zeros((4, 4, 4), np.float32), spacing=(-1, 1, 1)))
    cli = cli_error(vmls_bin, "info", ML, "--set", "volume.spacing=[-1, 1, 1]")
    # The same sentence, each naming where the value came from.
    assert got == "vmls.Grid: " + cli.split(": ", 1)[1]
    assert "NaN" not in got and message(
        lambda: vmls.Grid(np.zeros((4, 4, 4), np.float32), origin=(0, float("nan"), 0)))


def test_nan_values_give_the_cli_message(vmls_bin, tmp_path):
    values = np.zeros((3, 4, 5), dtype=np.float32)
    values[2, 1, 3] = np.nan
    got = message(lambda: vmls.Grid(values))
    raw = tmp_path / "nan.raw"
    values.tofile(raw)
    scene = tmp_path / "nan.toml"
    scene.write_text(f'[volume]\nsource = "raw"\nfile = "{raw}"\ndims = [5, 4, 3]\n'
                     'dtype = "f32"\n')
    cli = cli_error(vmls_bin, "info", str(scene))
    assert got == "vmls.Grid: " + cli.split("': ", 1)[1]
    assert "sample (i, j, k) = (3, 1, 2) is nan" in got
    # Meshes and points go through the mesh readers' validation.
    pts = np.random.default_rng(1).random((10, 3))
    vals = np.ones(10)
    vals[4] = np.nan
    assert "vmls.Points" in message(lambda: vmls.Points(pts, vals))
    pts[2, 1] = np.inf
    assert "vmls.Points" in message(lambda: vmls.Points(pts, np.ones(10)))


def test_cell_indices_out_of_range():
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    for index in (4, -1):
        got = message(lambda: vmls.Mesh(pts, [[0, 1, 2, index]], np.zeros(4)))
        assert got == f"vmls.Mesh: tet 0 corner 3 is {index}, out of range for 4 points"


def test_volume_must_be_a_volume_and_fit_the_method():
    scene = vmls.Scene()
    assert "scene.volume takes a vmls.Grid" in message(lambda: setattr(scene, "volume", 3))
    scene.volume = vmls.Grid(np.ones((4, 4, 4), np.float32) * np.arange(4, dtype=np.float32))
    scene.set("reconstruction.method", "tet_linear")
    assert "tet_linear" in message(lambda: small(scene, 8).render())
    # Keys that describe a file's samples do not apply to samples in memory.
    assert "[volume] dims is given by the samples in memory" in message(
        lambda: scene.set("volume.dims", [4, 4, 4]))
    # method = "analytic" needs the Marschner-Lobb source, in memory as in a file.
    analytic = vmls.Scene()
    analytic.set("reconstruction.method", "analytic")
    assert "analytic" in message(
        lambda: setattr(analytic, "volume", vmls.Grid(np.zeros((4, 4, 4), np.float32))))


def test_a_memory_scene_file_is_refused_by_the_cli(vmls_bin, tmp_path):
    scene = vmls.Scene()
    scene.volume = vmls.Grid(np.arange(64, dtype=np.float32).reshape(4, 4, 4))
    path = tmp_path / "memory.toml"
    scene.to_toml(path)
    assert 'source = "memory"' in path.read_text()
    got = cli_error(vmls_bin, "render", str(path), "-o", str(tmp_path / "x.exr"))
    assert 'source = "memory" takes its samples from the Python module' in got
    # It reads back in Python, where a volume can be assigned again.
    again = vmls.Scene.from_toml(path)
    assert again.get("volume.source") == "memory"
    assert "takes its samples from the Python module" in message(lambda: again.render())


def test_load_errors_name_the_file(tmp_path):
    assert "the extension does not tell the format" in message(lambda: vmls.load(tmp_path / "x.unknown"))
    missing = tmp_path / "missing.vtk"
    assert str(missing) in message(lambda: vmls.load(missing))
    raw = tmp_path / "short.raw"
    raw.write_bytes(b"\0" * 10)
    got = message(lambda: vmls.load(raw, dims=[4, 4, 4], dtype="u8"))
    assert "has 10 bytes, expected 64" in got and str(raw) in got
    assert "unknown key 'colour' in [volume]" in message(
        lambda: vmls.load(raw, dims=[4, 4, 4], colour=1))
