// Meshes of mixed linear cells (VTK's tetra, voxel, hexahedron, wedge, pyramid) as a conforming
// tetrahedral mesh, and the count of every cell type a file holds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mesh/tet_mesh.h"

namespace vmls {

/// VTK's name of a cell type id ("tetra", "hexahedron", "quadratic_tetra", ...; "type N" for an
/// id VTK does not define).
std::string vtkCellTypeName(uint32_t type);

/// True for the linear solids vmls splits into tets: tetra (10), voxel (11), hexahedron (12),
/// wedge (13), pyramid (14).
bool isLinearSolid(uint32_t type);

/// A VTK cell list: cell c has type types[c] and the point ids connectivity[offsets[c] ..
/// offsets[c + 1]) (offsets has one entry more than types, offsets[0] = 0, as in VTK 5.1 and XML
/// files).
struct VtkCells {
    std::vector<uint32_t> types;
    std::vector<uint64_t> offsets{0};
    std::vector<uint64_t> connectivity;

    size_t size() const { return types.size(); }
};

/// Appends the tets of the linear solids of `cells` to mesh.tets and counts every cell by type in
/// mesh.cellCounts. Each solid is split by pulling from its lowest-numbered point: the tets join
/// that point to the triangles of the faces that do not contain it, a quadrilateral face split by
/// the diagonal through its own lowest-numbered point. Two cells that share a face therefore split
/// it the same way, and the mesh is conforming. Cells that are not linear solids (2-D cells,
/// quadratic cells, polyhedra, vertices) are counted in mesh.skippedCells, with one note on
/// stderr naming their types. A tet with a repeated point (a collapsed cell, as CFD codes write
/// wedges as hexahedra) is dropped; the others are oriented to positive volume. Throws Error
/// naming `where` for a cell whose point count does not fit its type, a point id out of range
/// (mesh.points must be set), offsets that are not ascending within the connectivity, or cells
/// of which none is a linear solid and some are not vertices (2-D or quadratic cells only: nothing
/// to render a volume from; a file of vertices only is scattered points).
void addVtkCells(TetMesh& mesh, const VtkCells& cells, const std::string& where);

/// The cells a file held by type, the solids first: "29791 hexahedron, 12 wedge; skipped: 5
/// triangle" ("" when the reader counted none).
std::string describeCells(const std::map<uint32_t, size_t>& cellCounts);

/// True when the counts hold a linear solid (the mesh is meant to have tets).
bool hasLinearSolids(const std::map<uint32_t, size_t>& cellCounts);

}  // namespace vmls
