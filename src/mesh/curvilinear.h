// A curvilinear grid as a conforming tetrahedral mesh: each hexahedral cell split into 5 tets,
// coincident grid points welded, degenerate tets dropped, and the grid's one-rings kept.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesh/plot3d.h"
#include "mesh/tet_mesh.h"

namespace vmls {

/// The mesh of a curvilinear grid and how grid points map onto its vertices.
struct CurvilinearMesh {
    TetMesh mesh;                              // welded, validated (validate(mesh, true) passes)
    std::vector<uint32_t> vertexOf;            // grid index -> mesh vertex, UINT32_MAX if blanked
    std::vector<std::vector<uint32_t>> rings;  // per mesh vertex: the vertices of its grid
                                               // neighbours (i±1, j±1, k±1 of every grid point
                                               // welded into it; unblanked only), unique, sorted,
                                               // without itself
    size_t weldedPoints = 0;   // grid points merged into an earlier coincident one
    size_t blankedPoints = 0;  // grid points IBLANK left out
    size_t droppedTets = 0;    // degenerate: a repeated vertex after welding, or |volume| <= 1e-10
                               // x the mean |volume|
    size_t cells = 0;          // hexahedra with all 8 corners used
};

/// Splits every hexahedral cell whose 8 corners are all unblanked into 5 tets, alternating the
/// split with the parity of (i+j+k) so that neighbouring cells' face diagonals match (conforming
/// mesh); coincident points (exactly equal coordinates) are welded into one vertex (value: the
/// mean); degenerate tets dropped; tets oriented to positive volume. Every unblanked point is a
/// vertex. mesh.file = grid.file, mesh.format = grid.format, mesh.valueName = grid.valueName.
/// Throws Error (naming grid.file) when the result fails validate(mesh, true).
CurvilinearMesh tetrahedralize(const CurvilinearGrid& grid);

}  // namespace vmls
