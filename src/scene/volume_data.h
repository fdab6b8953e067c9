// The samples of a scene before MLS sees them: a regular grid, a tetrahedral mesh, scattered
// points or a curvilinear grid, read from [volume]'s file or handed over in memory (the Python
// module), checked the same way either way.
#pragma once

#include <optional>
#include <string>

#include "base/scene.h"
#include "mesh/cells.h"
#include "mesh/mesh_io.h"
#include "mesh/plot3d.h"
#include "mesh/tet_mesh.h"
#include "volume/regular_grid.h"

namespace vmls {

/// Exactly one of grid, mesh and curvilinear is set.
struct VolumeData {
    std::optional<RegularGrid> grid;             // its samples may be borrowed (RegularGrid::owner)
    std::optional<TetMesh> mesh;                 // tets, or none for scattered points
    std::optional<CurvilinearGrid> curvilinear;  // tetrahedralized when prepared

    /// A mesh, scattered points or a curvilinear grid: samples without a grid's index.
    bool irregular() const { return !grid.has_value(); }
    /// One line for messages and listings: "a 41x41x41 grid", "8278 points, 51419 tets".
    std::string summary() const;
};

/// Throws Error "<where> dims = [...]: ..." unless every axis has >= 2 samples, and "<where>
/// spacing = [...]: ..." unless every spacing is finite and > 0. `where` names the origin: "FILE:
/// [volume]" for a scene file, "vmls.Grid:" for the Python module.
void checkGridGeometry(const uvec3& dims, const dvec3& spacing, const std::string& where);

/// A grid given in memory (`what` names it in messages): checked as a raw file's grid is, with
/// its value range set.
VolumeData gridVolume(RegularGrid grid, const std::string& what);

/// Points with values and, unless `scattered`, tets over them, given in memory (mesh.file names
/// them in messages): validate()d as the mesh readers do (inverted tets are reoriented).
VolumeData meshVolume(TetMesh mesh, bool scattered);

/// Points with values and a VTK cell list over them (mesh/cells.h), given in memory (mesh.file
/// names them): the linear solids split into tets and the rest counted, as the VTK readers do,
/// then checked as meshVolume does; a list of vertices only gives scattered points.
VolumeData cellsVolume(TetMesh mesh, const VtkCells& cells);

/// A curvilinear grid given in memory (grid.file names it): sizes and finite values checked.
VolumeData curvilinearVolume(CurvilinearGrid grid);

/// A legacy VTK data set as samples: STRUCTURED_POINTS a regular grid, STRUCTURED_GRID and
/// RECTILINEAR_GRID a curvilinear grid (checked as in memory), the others a mesh or points.
VolumeData vtkVolume(VtkDataset dataset);

/// A file that describes itself (base/data_format.h: VTK, VTK XML, NRRD, TetGen, x y z f) as
/// samples: its extension picks the reader and its data decide grid, mesh or points; `array`
/// picks a VTK point array by name (empty: the first scalars). Throws Error naming the file.
VolumeData readDataFile(const std::filesystem::path& file, const std::string& array);

/// The samples [volume] names, read from its file (or sampled: Marschner-Lobb), as vmls render
/// reads them. Throws Error naming the file; source = "memory" has no file and is refused.
VolumeData readVolume(const Scene& scene);

}  // namespace vmls
