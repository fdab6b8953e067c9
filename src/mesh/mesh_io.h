// Readers and a writer of irregular data: legacy VTK (every data set type, ASCII and big-endian
// BINARY; the structured ones keep their geometry for scene/volume_data), TetGen .node/.ele
// (through TetGen's own loaders), scattered points (.node without .ele, or an "x y z f" text
// table), chosen by the file's extension. Every reader validates what it read
// (mesh/tet_mesh.h validate()) and throws Error naming the file and the problem.
#pragma once

#include <filesystem>
#include <string>

#include "mesh/tet_mesh.h"

namespace vmls {

struct MeshReadOptions {
    /// VTK: the point array that gives the values, by name; empty = the first SCALARS array (else
    /// the first one-component FIELD array). An array with several components gives its norm.
    std::string arrayName;
    /// Run validate() on the result (off only for tests that look at raw reader output).
    bool validate = true;
};

/// Reads by extension: .vtk and VTK XML (unstructured grids and polydata; a structured data set is
/// an error naming its type), .node (with the .ele beside it if there is one), .ele (with its
/// .node), .xyzf / .txt (scattered points).
TetMesh readMesh(const std::filesystem::path& file, const MeshReadOptions& options = {});

/// A legacy VTK data set: the points (given, or made from a rectilinear grid's coordinates) with
/// the chosen point values, the tets of an unstructured grid, and a structured set's geometry.
struct VtkDataset {
    std::string type;  // "unstructured_grid", "polydata", "structured_points", "structured_grid",
                       // "rectilinear_grid" (as DATASET names it, lower case)
    TetMesh mesh;      // structured_points: no points, only values (x fastest)
    glm::uvec3 dims{0};                   // the structured types: points per axis
    dvec3 origin{0.0}, spacing{1.0};      // structured_points
    size_t skippedCells = 0;              // polydata: vertices, lines, polygons, strips (unused)
};

/// Every legacy data set type, versions 2.0 to 5.1, ASCII and BINARY. The values are checked
/// against the point count; an unstructured grid or polydata is validate()d as a mesh (when
/// options.validate); the structured types are checked where they are turned into grids.
VtkDataset readVtkDataset(const std::filesystem::path& file, const MeshReadOptions& options = {});

/// An unstructured grid or polydata's points as a mesh (readVtkDataset); a structured data set is
/// an error naming its type (scene/volume_data reads those as grids).
TetMesh readVtk(const std::filesystem::path& file, const MeshReadOptions& options = {});
/// base.node (+ base.ele when withEle) through tetgenio; value = the first node attribute.
TetMesh readTetGen(const std::filesystem::path& base, bool withEle,
                   const MeshReadOptions& options = {});
/// Lines "x y z f"; '#' starts a comment; blank lines are skipped.
TetMesh readXyzf(const std::filesystem::path& file, const MeshReadOptions& options = {});

/// Writes base.node (x y z and the value as the one attribute) and, when the mesh has tets,
/// base.ele, both 0-based; returns the paths written.
std::vector<std::filesystem::path> writeTetGen(const TetMesh& mesh,
                                               const std::filesystem::path& base);

/// base path of "dir/name.node" or "dir/name.ele" (the extension removed).
std::filesystem::path stripMeshExtension(const std::filesystem::path& file);

}  // namespace vmls
