"""Regular grids from numpy: the same image as the scene file, no copy of a float32 array, the
image object, its files, progress and the GIL."""

import threading

import numpy as np
import pytest

import vmls
from conftest import ROOT, marschner_lobb, rmse, small


@pytest.fixture(scope="module")
def ml_scene_image():
    scene = small(vmls.Scene.from_toml(ROOT / "scenes" / "marschner_lobb.toml"))
    image, stats = scene.render(validate=True)
    return image, stats


def ml_grid(values=None):
    return vmls.Grid(marschner_lobb() if values is None else values, spacing=(0.05, 0.05, 0.05),
                     origin=(-1.0, -1.0, -1.0))


def test_numpy_grid_renders_as_the_scene_file(ml_scene_image):
    file_image, file_stats = ml_scene_image
    scene = small(vmls.Scene.from_toml(ROOT / "scenes" / "marschner_lobb.toml"))
    scene.volume = ml_grid()
    image, stats = scene.render(validate=True)
    assert image.shape == (48, 48, 4) and image.dtype == np.float32
    assert np.all(np.isfinite(image)) and float(image[..., 3].max()) > 0.1
    assert rmse(image, file_image) == 0.0
    assert stats["mls_evaluations"] == file_stats["mls_evaluations"]
    assert stats["scheme"] == "adaptive"


def test_a_float32_grid_is_not_copied():
    values = marschner_lobb()
    address = values.__array_interface__["data"][0]
    grid = ml_grid(values)
    assert grid.values is values
    assert grid.samples_address == address
    scene = small(vmls.Scene(), 16)
    scene.volume = grid
    _, stats = scene.render(validate=True)
    # The renderer uploaded from the array's own buffer.
    assert stats["samples_borrowed"] is True
    assert stats["samples_address"] == address


def test_other_layouts_are_converted_once_and_render_the_same(ml_scene_image):
    file_image, _ = ml_scene_image
    values = marschner_lobb()
    for converted in (values.astype(np.float64), np.asfortranarray(values)):
        grid = ml_grid(converted)
        assert grid.samples_address != converted.__array_interface__["data"][0]
        scene = small(vmls.Scene.from_toml(ROOT / "scenes" / "marschner_lobb.toml"))
        scene.volume = grid
        image, _ = scene.render(validate=True)
        assert rmse(image, file_image) == 0.0


def test_axes_follow_the_raw_layout():
    # values[k, j, i] is sample (i, j, k): a ramp along x gives dims (nx, ny, nz) and a range.
    values = np.zeros((3, 4, 5), dtype=np.float32)
    values[:, :, :] = np.arange(5, dtype=np.float32)
    grid = vmls.Grid(values, spacing=(1, 2, 3), origin=(0.5, 0, 0))
    assert grid.dims == (5, 4, 3)
    assert grid.spacing == (1.0, 2.0, 3.0)
    assert grid.origin == (0.5, 0.0, 0.0)
    assert grid.value_range == (0.0, 4.0)


def test_the_image_shows_itself_and_saves_like_vmls_render(tmp_path, ml_scene_image):
    image, stats = ml_scene_image
    assert isinstance(image, vmls.Image)
    png = image._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 100
    written = image.save(tmp_path / "ml.exr", stats)
    assert written.endswith("ml.png")
    for name in ("ml.exr", "ml.png", "ml.json"):
        assert (tmp_path / name).stat().st_size > 0
    assert (tmp_path / "ml.png").read_bytes()[:8] == png[:8]
    assert image[..., 3]._repr_png_() is None  # a slice shows as an array


def test_progress_reaches_the_callback():
    calls = []
    scene = small(vmls.Scene(), 32)
    scene.render(progress=lambda stage, done, total: calls.append((stage, done, total)))
    assert any(stage == "render" for stage, _, _ in calls)
    stage, done, total = [c for c in calls if c[0] == "render"][-1]
    assert done == total > 0


def test_an_error_in_the_callback_propagates():
    def fail(stage, done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        small(vmls.Scene(), 16).render(progress=fail)


def test_the_gil_is_released_while_rendering():
    ticks = 0
    stop = threading.Event()

    def count():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        small(vmls.Scene(), 96).render()
    finally:
        stop.set()
        t.join()
    # Holding the GIL for the whole render would leave the counter at a few switch intervals.
    assert ticks > 100000


def test_reference_renderer_agrees_with_the_gpu():
    scene = small(vmls.Scene(), 24)
    scene.set("integration.scheme", "standard")
    gpu, _ = scene.render(validate=True)
    cpu, stats = scene.render(reference=True)
    assert stats["renderer"] == "cpu-reference"
    assert rmse(gpu, cpu) < 2e-3


def test_devices_lists_the_usable_device():
    devices = vmls.devices()
    assert devices and any(d["usable"] for d in devices)


def test_scheme_auto_records_its_choice():
    scene = small(vmls.Scene.from_toml(ROOT / "scenes" / "marschner_lobb.toml"))
    scene.set("integration.scheme", "auto")
    scene.set("integration.target_rmse", 0.02)
    image, stats = scene.render(validate=True)
    assert np.all(np.isfinite(image))
    choice = stats["auto_choice"]
    assert stats["scheme"] == choice["scheme"] and choice["scheme"] in ("standard", "adaptive")
    assert choice["target_rmse"] == 0.02 and choice["met"]
    assert choice["pilot_rmse"] <= 0.75 * 0.02
    assert scene.get("integration.scheme") == "auto"  # the scene keeps asking for auto
