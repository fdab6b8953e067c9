// Reading [volume] into VolumeData, and the checks in-memory samples share with the readers.
#include "scene/volume_data.h"

#include <cctype>
#include <cmath>

#include "core/error.h"
#include "core/format_vec.h"
#include "mesh/mesh_io.h"
#include "scene/grid_loading.h"

namespace vmls {

std::string VolumeData::summary() const {
    if (grid) return cat("a ", grid->dims.x, "x", grid->dims.y, "x", grid->dims.z, " grid");
    if (curvilinear)
        return cat("a ", curvilinear->dims.x, "x", curvilinear->dims.y, "x", curvilinear->dims.z,
                   " curvilinear grid");
    if (mesh && mesh->scattered()) return cat(mesh->points.size(), " scattered points");
    if (mesh) return cat(mesh->points.size(), " points, ", mesh->tets.size(), " tets");
    return "no samples";
}

void checkGridGeometry(const uvec3& dims, const dvec3& spacing, const std::string& where) {
    for (int a = 0; a < 3; ++a)
        if (dims[a] < 2)
            fail(where, " dims = [", dims.x, ", ", dims.y, ", ", dims.z,
                 "]: every axis needs at least 2 samples");
    for (int a = 0; a < 3; ++a)
        if (!(spacing[a] > 0.0) || !std::isfinite(spacing[a]))
            fail(where, " spacing = ", formatVec(spacing), ": every spacing must be finite and > 0");
}

VolumeData gridVolume(RegularGrid grid, const std::string& what) {
    checkGridGeometry(grid.dims, grid.spacing, what + ":");
    const size_t count = size_t(grid.dims.x) * grid.dims.y * grid.dims.z;
    if (grid.samples().size() != count)
        fail(what, ": ", grid.samples().size(), " samples for dims ", grid.dims.x, " x ",
             grid.dims.y, " x ", grid.dims.z, " = ", count);
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(grid.origin[a]))
            fail(what, ": origin = ", formatVec(grid.origin), " must be finite");
    grid.checkFinite(what);
    grid.updateValueRange();
    VolumeData data;
    data.grid = std::move(grid);
    return data;
}

VolumeData meshVolume(TetMesh mesh, bool scattered) {
    if (mesh.points.empty()) fail(mesh.file.string(), ": no points");
    if (scattered && !mesh.tets.empty())
        fail(mesh.file.string(), ": scattered points have no cells, but ", mesh.tets.size(),
             " were given");
    validate(mesh, !scattered);
    VolumeData data;
    data.mesh = std::move(mesh);
    return data;
}

VolumeData curvilinearVolume(CurvilinearGrid grid) {
    const size_t count = size_t(grid.dims.x) * grid.dims.y * grid.dims.z;
    for (int a = 0; a < 3; ++a)
        if (grid.dims[a] < 2)
            fail(grid.file.string(), ": dims = [", grid.dims.x, ", ", grid.dims.y, ", ",
                 grid.dims.z, "]: every axis needs at least 2 points");
    if (grid.points.size() != count || grid.values.size() != count)
        fail(grid.file.string(), ": ", grid.points.size(), " points and ", grid.values.size(),
             " values for a ", grid.dims.x, " x ", grid.dims.y, " x ", grid.dims.z, " grid of ",
             count, " points");
    for (size_t n = 0; n < count; ++n) {
        const dvec3& x = grid.points[n];
        if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z) ||
            !std::isfinite(grid.values[n]))
            fail(grid.file.string(), ": point ", n, " (i fastest) at ", formatVec(x),
                 " with value ", grid.values[n],
                 "; every position and value must be finite (this is the first bad one)");
    }
    VolumeData data;
    data.curvilinear = std::move(grid);
    return data;
}

VolumeData vtkVolume(VtkDataset d) {
    const std::string name = d.mesh.file.string();
    if (d.type == "structured_points") {
        RegularGrid grid;
        grid.dims = d.dims;
        grid.origin = d.origin;
        grid.spacing = d.spacing;
        grid.values.assign(d.mesh.values.begin(), d.mesh.values.end());
        return gridVolume(std::move(grid), name);
    }
    if (d.type == "structured_grid" || d.type == "rectilinear_grid") {
        CurvilinearGrid grid;
        grid.dims = d.dims;
        grid.points = std::move(d.mesh.points);
        grid.values = std::move(d.mesh.values);
        grid.file = d.mesh.file;
        grid.format = d.mesh.format;
        grid.valueName = d.mesh.valueName;
        return curvilinearVolume(std::move(grid));
    }
    VolumeData data;
    data.mesh = std::move(d.mesh);
    return data;
}

VolumeData readVolume(const Scene& scene) {
    const VolumeParams& volume = scene.volume;
    VolumeData data;
    switch (volume.source) {
        case VolumeSource::MarschnerLobb:
        case VolumeSource::Raw:
            data.grid = loadRegularGrid(volume, scene.file);
            break;
        case VolumeSource::Mesh: {
            MeshReadOptions options;
            options.arrayName = volume.array;
            std::string ext = volume.file.extension().string();
            for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
            if (ext == ".vtk") return vtkVolume(readVtkDataset(volume.file, options));
            data.mesh = readMesh(volume.file, options);
            break;
        }
        case VolumeSource::Plot3d:
            data.curvilinear = readPlot3d(volume.file, volume.solution,
                                          volume.array.empty() ? "density" : volume.array);
            break;
        case VolumeSource::Memory:
            fail(scene.file.string(), ": [volume] source = \"memory\" takes its samples from the "
                 "Python module (scene.volume = vmls.Grid(...) and the like); to render from a "
                 "file, name it: source = \"raw\", \"mesh\" or \"plot3d\" with file = \"...\"");
    }
    return data;
}

}  // namespace vmls
