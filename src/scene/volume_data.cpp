// Reading [volume] into VolumeData, and the checks in-memory samples share with the readers.
#include "scene/volume_data.h"

#include <cctype>
#include <cmath>

#include "base/data_format.h"
#include "core/error.h"
#include "core/format_vec.h"
#include "mesh/mesh_io.h"
#include "mesh/vtk_xml.h"
#include "scene/grid_loading.h"
#include "volume/nrrd.h"

namespace vmls {

std::string VolumeData::summary() const {
    if (grid) return cat("a ", grid->dims.x, "x", grid->dims.y, "x", grid->dims.z, " grid");
    if (curvilinear)
        return cat("a ", curvilinear->dims.x, "x", curvilinear->dims.y, "x", curvilinear->dims.z,
                   " curvilinear grid",
                   curvilinear->moreBlocks.empty()
                       ? std::string()
                       : cat(" and ", curvilinear->moreBlocks.size(), " more blocks"));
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

VolumeData cellsVolume(TetMesh mesh, const VtkCells& cells) {
    if (mesh.points.empty()) fail(mesh.file.string(), ": no points");
    addVtkCells(mesh, cells, mesh.file.string());
    const bool scattered = !hasLinearSolids(mesh.cellCounts);
    return meshVolume(std::move(mesh), scattered);
}

VolumeData curvilinearVolume(CurvilinearGrid grid) {
    // Each block of a multi-block grid (moreBlocks) is checked as the first is.
    auto check = [&](const CurvilinearGrid& b) {
        const std::string name =
            grid.file.string() + (grid.moreBlocks.empty() ? "" : cat(" block ", b.block));
        const size_t count = size_t(b.dims.x) * b.dims.y * b.dims.z;
        for (int a = 0; a < 3; ++a)
            if (b.dims[a] < 2)
                fail(name, ": dims = [", b.dims.x, ", ", b.dims.y, ", ", b.dims.z,
                     "]: every axis needs at least 2 points");
        if (b.points.size() != count || b.values.size() != count ||
            (!b.blank.empty() && b.blank.size() != count))
            fail(name, ": ", b.points.size(), " points, ", b.values.size(), " values and ",
                 b.blank.size(), " IBLANK values for a ", b.dims.x, " x ", b.dims.y, " x ",
                 b.dims.z, " grid of ", count, " points");
        for (size_t n = 0; n < count; ++n) {
            const dvec3& x = b.points[n];
            if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z) ||
                !std::isfinite(b.values[n]))
                fail(name, ": point ", n, " (i fastest) at ", formatVec(x), " with value ",
                     b.values[n],
                     "; every position and value must be finite (this is the first bad one)");
        }
    };
    check(grid);
    for (const CurvilinearGrid& b : grid.moreBlocks) check(b);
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

VolumeData readDataFile(const std::filesystem::path& file, const std::string& array) {
    MeshReadOptions options;
    options.arrayName = array;
    const std::optional<DataFormat> format = dataFormatOf(file);
    if (!format || *format == DataFormat::Raw)
        fail(file.string(), ": ", format ? "a raw file does not describe itself"
                                         : "the extension does not tell the format",
             "; vmls reads ", knownDataExtensions(), " (raw files with source = \"raw\" and "
             "their dims and dtype, PLOT3D with source = \"plot3d\")");
    switch (*format) {
        case DataFormat::LegacyVtk: return vtkVolume(readVtkDataset(file, options));
        case DataFormat::VtkXml: return vtkVolume(readVtkXml(file, options));
        case DataFormat::Nrrd: return gridVolume(readNrrd(file), file.string());
        case DataFormat::TetGen:
        case DataFormat::PointTable:
        case DataFormat::Raw: break;
    }
    VolumeData data;
    data.mesh = readMesh(file, options);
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
        case VolumeSource::Mesh: return readDataFile(volume.file, volume.array);
        case VolumeSource::Plot3d:
            data.curvilinear = readPlot3d(volume.file, volume.solution,
                                          volume.array.empty() ? "density" : volume.array,
                                          volume.block);
            break;
        case VolumeSource::Memory:
            fail(scene.file.string(), ": [volume] source = \"memory\" takes its samples from the "
                 "Python module (scene.volume = vmls.Grid(...) and the like); to render from a "
                 "file, name it: source = \"raw\", \"mesh\" or \"plot3d\" with file = \"...\"");
    }
    return data;
}

}  // namespace vmls
