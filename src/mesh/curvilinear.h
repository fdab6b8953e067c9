// A curvilinear grid of one or more blocks as a conforming tetrahedral mesh: each hexahedral cell
// split into 5 tets, coincident grid points welded (within and across blocks), degenerate tets and
// folded cells dropped, and the grid's one-rings kept.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/plot3d.h"
#include "mesh/tet_mesh.h"

namespace vmls {

/// The mesh of a curvilinear grid and how grid points map onto its vertices. A grid index of a
/// grid with moreBlocks runs over the blocks in order: block b's point (i, j, k) is the points
/// of the blocks before it plus i + ni*(j + nj*k).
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
    size_t cells = 0;          // hexahedra with all 8 corners used (folded ones included)
    size_t foldedCells = 0;    // cells left out: a tet of theirs is inverted against the block
    size_t duplicateCells = 0;  // cells left out: another block's cell has the same 8 vertices
    std::string foldedWhere;    // the first few folded cells: "block 1 (i, j, k) = (3, 4, 5), ..."
};

/// Splits every hexahedral cell whose 8 corners are all unblanked into 5 tets, alternating the
/// split with the parity of (i+j+k) so that neighbouring cells' face diagonals match (conforming
/// mesh; across welded block interfaces too, as far as the blocks' parities allow); coincident
/// points (exactly equal coordinates, in any blocks) are welded into one vertex (value: the mean);
/// degenerate tets dropped. Each block's handedness is the sign most of its tets' volumes have;
/// a cell with a tet of the other sign is folded or inverted and left out (its points stay
/// vertices), with one warning on stderr naming the count and the first few cells. In a grid of
/// several blocks a cell whose 8 vertices another block's cell already has (overlapping blocks
/// that share points) is left out too. Tets are oriented to positive volume. Every unblanked
/// point is a vertex. mesh.file = grid.file, mesh.format = grid.format, mesh.valueName =
/// grid.valueName. Throws Error (naming grid.file) when most cells are folded (not a usable
/// grid) or the result fails validate(mesh, true).
CurvilinearMesh tetrahedralize(const CurvilinearGrid& grid);

}  // namespace vmls
