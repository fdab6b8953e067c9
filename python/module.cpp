// The compiled half of the Python module (`vmls._vmls`): scenes with the scene files' keys and
// checks, volumes from memory (a float32 grid is borrowed, not copied) or from any file vmls
// reads, and renders into buffers numpy views without copying. python/vmls/__init__.py is the
// public face; it converts arrays and shapes before they reach this file.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "base/camera.h"
#include "base/image.h"
#include "base/scene_settings.h"
#include "core/error.h"
#include "core/progress.h"
#include "distributed/bricked_render.h"
#include "gpu/vulkan_context.h"
#include "io/image_io.h"
#include "io/scene_file.h"
#include "reference/reference_renderer.h"
#include "scene/auto_scheme.h"
#include "scene/outputs.h"
#include "scene/prepared_scene.h"
#include "scene/render_scene.h"
#include "scene/stability_warnings.h"
#include "scene/tables.h"
#include "scene/volume_data.h"

namespace py = pybind11;

namespace vmls {
namespace {

/// Keeps a Python buffer alive (and exported) for as long as C++ reads it; released with the
/// GIL held, from whichever thread drops the last reference.
std::shared_ptr<const void> holdBuffer(py::buffer_info info) {
    auto* held = new py::buffer_info(std::move(info));
    return std::shared_ptr<const void>(held, [](const py::buffer_info* b) {
        py::gil_scoped_acquire gil;
        delete b;
    });
}

/// Whether a buffer's items are T (numpy spells int64 'l' where pybind11 expects 'q').
template <class T>
bool holds(const py::buffer_info& info) {
    std::string format = info.format;
    if (!format.empty() && (format[0] == '@' || format[0] == '=' || format[0] == '<'))
        format.erase(0, 1);
    if (info.itemsize != py::ssize_t(sizeof(T)) || format.size() != 1) return false;
    if constexpr (std::is_same_v<T, int64_t>) return format == "l" || format == "q";
    return format == py::format_descriptor<T>::format();
}

/// A C-contiguous buffer of `ndim` dimensions holding T (the Python layer converts to this).
template <class T>
py::buffer_info contiguous(const py::buffer& buffer, py::ssize_t ndim, const char* what) {
    py::buffer_info info = buffer.request();
    if (!holds<T>(info) || info.ndim != ndim)
        fail(what, ": expected a C-contiguous ", ndim, "-D array of ",
             py::format_descriptor<T>::format(), ", got format '", info.format, "' with ",
             info.ndim, " dimensions");
    py::ssize_t stride = py::ssize_t(sizeof(T));
    for (py::ssize_t d = ndim - 1; d >= 0; --d) {
        if (info.shape[size_t(d)] > 1 && info.strides[size_t(d)] != stride)
            fail(what, ": expected a C-contiguous array");
        stride *= info.shape[size_t(d)];
    }
    return info;
}

/// Samples from memory or from a file, shared by every scene they are assigned to.
struct PyVolume {
    std::shared_ptr<const VolumeData> data;

    std::string kind() const {
        if (data->grid) return "grid";
        if (data->curvilinear) return "curvilinear";
        return data->mesh->scattered() ? "points" : "mesh";
    }
    const RegularGrid& grid() const {
        if (!data->grid) fail("this volume is ", data->summary(), ", not a regular grid");
        return *data->grid;
    }
};

PyVolume share(VolumeData data) {
    // A grid read from a file owns its samples: they move behind a shared pointer once, so that
    // every render borrows them instead of copying.
    if (data.grid && !data.grid->borrowed.data()) {
        auto owned = std::make_shared<std::vector<float>>(std::move(data.grid->values));
        data.grid->values.clear();
        data.grid->borrowed = std::span<const float>(*owned);
        data.grid->owner = owned;
    }
    return {std::make_shared<const VolumeData>(std::move(data))};
}

PyVolume makeGrid(const py::buffer& values, const std::array<double, 3>& spacing,
                  const std::array<double, 3>& origin) {
    py::buffer_info info = contiguous<float>(values, 3, "vmls.Grid values");
    RegularGrid grid;
    grid.dims = uvec3(uint32_t(info.shape[2]), uint32_t(info.shape[1]), uint32_t(info.shape[0]));
    grid.spacing = dvec3(spacing[0], spacing[1], spacing[2]);
    grid.origin = dvec3(origin[0], origin[1], origin[2]);
    grid.borrowed = std::span<const float>(static_cast<const float*>(info.ptr), size_t(info.size));
    grid.owner = holdBuffer(std::move(info));
    return share(gridVolume(std::move(grid), "vmls.Grid"));
}

std::vector<dvec3> positions(const py::buffer& xyz, const char* what) {
    py::buffer_info info = contiguous<double>(xyz, 2, what);
    if (info.shape[1] != 3) fail(what, ": expected shape (n, 3), got (", info.shape[0], ", ",
                                 info.shape[1], ")");
    const auto* p = static_cast<const double*>(info.ptr);
    std::vector<dvec3> out(size_t(info.shape[0]));
    for (size_t i = 0; i < out.size(); ++i) out[i] = dvec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    return out;
}

std::vector<double> scalars(const py::buffer& values, const char* what) {
    py::buffer_info info = contiguous<double>(values, 1, what);
    const auto* p = static_cast<const double*>(info.ptr);
    return std::vector<double>(p, p + info.shape[0]);
}

PyVolume makeMesh(const py::buffer& xyz, const std::optional<py::buffer>& cells,
                  const py::buffer& values, const std::string& what, const std::string& valueName,
                  size_t skippedCells) {
    TetMesh mesh;
    mesh.file = what;
    mesh.format = "memory";
    mesh.valueName = valueName;
    mesh.skippedCells = skippedCells;
    const std::string pointsWhat = what + " points";
    const std::string valuesWhat = what + " values";
    mesh.points = positions(xyz, pointsWhat.c_str());
    mesh.values = scalars(values, valuesWhat.c_str());
    if (mesh.values.size() != mesh.points.size())
        fail(what, ": ", mesh.points.size(), " points but ", mesh.values.size(),
             " values; every point needs one value");
    if (cells) {
        const std::string cellsWhat = what + " cells";
        py::buffer_info info = contiguous<int64_t>(*cells, 2, cellsWhat.c_str());
        if (info.shape[1] != 4)
            fail(what, ": cells must have shape (m, 4) (tetrahedra), got (", info.shape[0], ", ",
                 info.shape[1], ")");
        const auto* c = static_cast<const int64_t*>(info.ptr);
        mesh.tets.resize(size_t(info.shape[0]));
        for (size_t t = 0; t < mesh.tets.size(); ++t)
            for (size_t k = 0; k < 4; ++k) {
                const int64_t index = c[4 * t + k];
                if (index < 0 || uint64_t(index) >= mesh.points.size())
                    fail(what, ": tet ", t, " corner ", k, " is ", index,
                         ", out of range for ", mesh.points.size(), " points");
                mesh.tets[t][k] = uint32_t(index);
            }
    }
    return share(meshVolume(std::move(mesh), !cells));
}

/// A VTK cell list (pyvista's celltypes, offsets with one entry more, connectivity) over points.
PyVolume makeCellMesh(const py::buffer& xyz, const py::buffer& types, const py::buffer& offsets,
                      const py::buffer& connectivity, const py::buffer& values,
                      const std::string& what, const std::string& valueName) {
    TetMesh mesh;
    mesh.file = what;
    mesh.format = "memory";
    mesh.valueName = valueName;
    const std::string pointsWhat = what + " points", valuesWhat = what + " values";
    mesh.points = positions(xyz, pointsWhat.c_str());
    mesh.values = scalars(values, valuesWhat.c_str());
    if (mesh.values.size() != mesh.points.size())
        fail(what, ": ", mesh.points.size(), " points but ", mesh.values.size(),
             " values; every point needs one value");
    auto ints = [&](const py::buffer& b, const char* name) {
        const std::string label = cat(what, " ", name);
        py::buffer_info info = contiguous<int64_t>(b, 1, label.c_str());
        const auto* p = static_cast<const int64_t*>(info.ptr);
        std::vector<uint64_t> out(size_t(info.shape[0]));
        for (size_t i = 0; i < out.size(); ++i) {
            if (p[i] < 0) fail(label, ": entry ", i, " is ", p[i], ", not an index or type");
            out[i] = uint64_t(p[i]);
        }
        return out;
    };
    VtkCells cells;
    for (uint64_t t : ints(types, "cell types")) {
        if (t > 255) fail(what, " cell types: ", t, " is not a VTK cell type (0 .. 255)");
        cells.types.push_back(uint32_t(t));
    }
    cells.offsets = ints(offsets, "cell offsets");
    cells.connectivity = ints(connectivity, "cell connectivity");
    return share(cellsVolume(std::move(mesh), cells));
}

PyVolume makeCurvilinear(const py::buffer& xyz, const py::buffer& values,
                         const std::array<uint32_t, 3>& dims, const std::string& valueName) {
    CurvilinearGrid grid;
    grid.dims = uvec3(dims[0], dims[1], dims[2]);
    grid.file = "vmls.Curvilinear";
    grid.format = "memory";
    grid.valueName = valueName;
    grid.points = positions(xyz, "vmls.Curvilinear xyz");
    grid.values = scalars(values, "vmls.Curvilinear values");
    return share(curvilinearVolume(std::move(grid)));
}

PyVolume loadVolume(const std::string& text) {
    return share(readVolume(parseScene(text, "vmls.load")));
}

/// A scene: the scene file's sections, and the samples in memory when [volume] source =
/// "memory". Every change goes through the scene-file reader, so that it checks what it checks
/// for files, with the same messages.
struct PyScene {
    Scene scene;
    std::shared_ptr<const VolumeData> samples;

    void set(const std::string& assignment) {
        scene = parseScene(sceneToToml(scene), scene.file, {assignment});
    }
    void setVolume(const PyVolume& volume) {
        const std::filesystem::path file = scene.file;
        Scene next = scene;
        next.volume = VolumeParams{};
        next.volume.source = VolumeSource::Memory;
        // The reader checks the other sections against the new source (method = "analytic"
        // needs the Marschner-Lobb source, for instance).
        scene = parseScene(sceneToToml(next), file);
        samples = volume.data;
    }
};

/// Float RGBA pixels, row 0 at the top, that numpy views through the buffer protocol.
struct PyPixels {
    Image image;
};

Image imageOf(const py::buffer& rgba) {
    py::buffer_info info = contiguous<float>(rgba, 3, "the image");
    if (info.shape[2] != 4) fail("the image: expected shape (height, width, 4)");
    Image image;
    image.height = uint32_t(info.shape[0]);
    image.width = uint32_t(info.shape[1]);
    const auto* p = static_cast<const float*>(info.ptr);
    image.pixels.resize(size_t(image.width) * image.height);
    for (size_t n = 0; n < image.pixels.size(); ++n)
        image.pixels[n] = vec4(p[4 * n], p[4 * n + 1], p[4 * n + 2], p[4 * n + 3]);
    return image;
}

struct RenderResult {
    PyPixels pixels;
    std::string stats;  // the stats JSON
    std::vector<std::string> warnings;
};

RenderResult render(const PyScene& s, bool reference, bool truth, int device, bool validate,
                    const std::optional<py::function>& progress) {
    const Scene scene = s.scene;
    const std::shared_ptr<const VolumeData> samples = s.samples;
    std::optional<py::error_already_set> callbackError;
    RenderResult result;
    {
        py::gil_scoped_release release;
        std::optional<ScopedProgressObserver> observer;
        if (progress)
            observer.emplace([&](const std::string& label, double done, double total) {
                py::gil_scoped_acquire gil;
                if (callbackError) return;
                try {
                    (*progress)(label, done, total);
                } catch (py::error_already_set& e) {
                    callbackError = std::move(e);
                }
            });
        Prepared p = prepareScene(scene, truth, samples.get());
        result.warnings = stabilityWarnings(p);
        GpuOptions gpu;
        gpu.device = device;
        gpu.validation = validate;
        // scheme = "auto": a pilot on the GPU picks the scheme (for reference renders too).
        resolveAutoScheme(p, gpu);
        if (p.autoChoice && p.autoChoice->warning) result.warnings.push_back(*p.autoChoice->warning);
        double tableMs = 0.0;
        const PreintTables tables = buildTables(p, tableMs);
        const CameraBasis camera = makeCameraBasis(p.scene.camera);
        Rendering rendering = reference
                                  ? renderReference(p.field(), tables, p.settings(), camera)
                                  : renderFitting(GpuContext(gpu), p, tables, camera);
        rendering.stats.tableMs = tableMs;
        JsonObject stats = statsJson(p, rendering.stats, reference ? "cpu-reference" : "gpu");
        if (!p.irregular || p.irregular->fromGrid) {
            // Where the renderer read the grid's samples: the caller's array when borrowed.
            stats.set("samples_borrowed", p.grid.borrowed.data() != nullptr);
            stats.set("samples_address", uint64_t(reinterpret_cast<uintptr_t>(p.grid.samples().data())));
        }
        result.stats = stats.str();
        result.pixels.image = std::move(rendering.image);
    }
    if (callbackError) throw std::move(*callbackError);
    return result;
}

}  // namespace
}  // namespace vmls

PYBIND11_MODULE(_vmls, m) {
    using namespace vmls;
    m.doc() = "vmls: Volume MLS ray casting (compiled part; import vmls instead)";
    m.attr("__version__") = VMLS_VERSION;

    // Every vmls error is bad input or a device that refused: a ValueError with vmls's message.
    static py::exception<Error> error(m, "Error", PyExc_ValueError);
    error.attr("__module__") = "vmls";
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const Error& e) {
            // Messages may quote bytes of a broken file: invalid UTF-8 is replaced, not lost.
            const std::string message = e.what();
            py::object text = py::reinterpret_steal<py::object>(
                PyUnicode_DecodeUTF8(message.data(), py::ssize_t(message.size()), "replace"));
            PyErr_SetObject(error.ptr(), text.ptr());
        }
    });

    py::class_<PyVolume>(m, "Volume")
        .def_property_readonly("kind", &PyVolume::kind)
        .def_property_readonly("summary", [](const PyVolume& v) { return v.data->summary(); })
        .def_property_readonly("dims", [](const PyVolume& v) {
            const uvec3 d = v.grid().dims;
            return std::array<uint32_t, 3>{d.x, d.y, d.z};
        })
        .def_property_readonly("spacing", [](const PyVolume& v) {
            const dvec3 s = v.grid().spacing;
            return std::array<double, 3>{s.x, s.y, s.z};
        })
        .def_property_readonly("origin", [](const PyVolume& v) {
            const dvec3 o = v.grid().origin;
            return std::array<double, 3>{o.x, o.y, o.z};
        })
        .def_property_readonly("value_range", [](const PyVolume& v) {
            if (v.data->grid) return std::array<double, 2>{v.data->grid->minValue, v.data->grid->maxValue};
            const std::vector<double>& values =
                v.data->mesh ? v.data->mesh->values : v.data->curvilinear->values;
            const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
            return std::array<double, 2>{*lo, *hi};
        })
        .def_property_readonly("samples_address", [](const PyVolume& v) {
            return uint64_t(reinterpret_cast<uintptr_t>(v.grid().samples().data()));
        });

    m.def("make_grid", &makeGrid, py::arg("values"), py::arg("spacing"), py::arg("origin"));
    m.def("make_mesh", &makeMesh, py::arg("points"), py::arg("cells"), py::arg("values"),
          py::arg("what"), py::arg("value_name"), py::arg("skipped_cells"));
    m.def("make_cell_mesh", &makeCellMesh, py::arg("points"), py::arg("types"),
          py::arg("offsets"), py::arg("connectivity"), py::arg("values"), py::arg("what"),
          py::arg("value_name"));
    m.def("make_curvilinear", &makeCurvilinear, py::arg("xyz"), py::arg("values"),
          py::arg("dims"), py::arg("value_name"));
    m.def("settings_keys", [] {
        // The settings table's sections and keys, in the order files list them.
        std::vector<std::pair<std::string, std::vector<std::string>>> out;
        const Scene defaults;
        forEachSection(defaults, [&](const auto& section, const auto&) {
            std::vector<std::string> keys;
            for (const auto& setting : section.keys) keys.emplace_back(setting.key);
            out.emplace_back(std::string(section.name), std::move(keys));
        });
        return out;
    });
    m.def("check_value", &checkSceneValue, py::arg("origin"), py::arg("assignment"),
          "checks table.key=value as --set does, naming origin in the message");
    m.def("load", &loadVolume, py::arg("scene_text"),
          "the volume a [volume] section names, read as vmls render reads it");

    py::class_<PyScene>(m, "Scene")
        .def(py::init([] {
            PyScene s;
            s.scene.file = "vmls.Scene";
            return s;
        }))
        .def_static("from_toml", [](const std::string& path) { return PyScene{loadScene(path), {}}; })
        .def_static("from_text", [](const std::string& text, const std::string& path) {
            return PyScene{parseScene(text, path), {}};
        })
        .def("set", &PyScene::set, py::arg("assignment"))
        .def("set_volume", &PyScene::setVolume)
        .def_property_readonly("in_memory", [](const PyScene& s) { return bool(s.samples); })
        .def_property_readonly("file", [](const PyScene& s) { return s.scene.file.string(); })
        .def("to_toml", [](const PyScene& s) { return sceneToToml(s.scene); })
        .def("settings_text", [](const PyScene& s) { return sceneSettingsText(s.scene); })
        .def("save", [](const PyScene& s, const std::string& path) { saveScene(path, s.scene); })
        .def("render", &render, py::arg("reference") = false, py::arg("truth") = false,
             py::arg("device") = -1, py::arg("validate") = false,
             py::arg("progress") = std::nullopt);

    py::class_<PyPixels>(m, "Pixels", py::buffer_protocol())
        .def_buffer([](PyPixels& p) {
            const auto w = py::ssize_t(p.image.width), h = py::ssize_t(p.image.height);
            return py::buffer_info(p.image.pixels.data(), sizeof(float),
                                   py::format_descriptor<float>::format(), 3, {h, w, py::ssize_t(4)},
                                   {w * py::ssize_t(sizeof(vec4)), py::ssize_t(sizeof(vec4)),
                                    py::ssize_t(sizeof(float))});
        });
    py::class_<RenderResult>(m, "RenderResult")
        .def_readonly("pixels", &RenderResult::pixels)
        .def_readonly("stats", &RenderResult::stats)
        .def_readonly("warnings", &RenderResult::warnings);

    m.def("encode_png", [](const py::buffer& rgba) {
        const std::vector<uint8_t> bytes = encodePng(imageOf(rgba));
        return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    });
    m.def("write_images", [](const std::string& exr, const py::buffer& rgba) {
        return writeImages(exr, imageOf(rgba)).string();
    });
    m.def("devices", [] {
        py::list out;
        for (const DeviceInfo& d : GpuContext::enumerateDevices()) {
            py::dict e;
            e["index"] = d.index;
            e["name"] = d.name;
            e["type"] = d.type;
            e["api_version"] = d.apiVersion;
            e["usable"] = d.suitable;
            e["reason"] = d.reason;
            out.append(e);
        }
        return out;
    });
}
