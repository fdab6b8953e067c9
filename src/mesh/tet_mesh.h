// Irregular data: a tetrahedral mesh or a cloud of scattered points, one scalar per point, and the
// geometric helpers the renderer and `vmls mesh` need (boxes, volumes, the boundary, spacing).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/math.h"
#include "points/point_set.h"

namespace vmls {

using Tet = std::array<uint32_t, 4>;
using Tri = std::array<uint32_t, 3>;

/// Points with one value each, and tetrahedra over them (none for scattered points).
struct TetMesh {
    std::vector<dvec3> points;
    std::vector<double> values;     // one per point
    std::vector<Tet> tets;          // point indices; empty for scattered points
    std::filesystem::path file;     // where it came from (messages name it)
    std::string format;             // "vtk ascii", "vtk binary", "tetgen", "xyzf", "generated"
    std::string valueName;          // the array the values came from ("|velocity|" for a norm)
    size_t skippedCells = 0;        // cells the reader dropped (not linear solids)
    std::map<uint32_t, size_t> cellCounts;  // VTK cell type id -> cells of it in the file
    size_t invertedFixed = 0;       // tets validate() found inverted and reoriented

    bool scattered() const { return tets.empty(); }
};

/// Axis-aligned bounding box of the points (zero box when there are none).
Box boundingBox(const std::vector<dvec3>& points);

/// Signed volume det(b - a, c - a, d - a) / 6: positive when d lies on the side of triangle
/// (a, b, c) that its counter-clockwise normal points to.
inline double signedVolume(const dvec3& a, const dvec3& b, const dvec3& c, const dvec3& d) {
    return glm::dot(glm::cross(b - a, c - a), d - a) / 6.0;
}
inline double tetVolume(const TetMesh& m, const Tet& t) {
    return signedVolume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
}

/// Faces used by exactly one tet, wound so that their normal cross(b - a, c - a) points away from
/// the tet's fourth vertex (outward). Throws Error naming mesh.file when a face is shared by more
/// than two tets. Indices must be in range (validate() checks that first).
std::vector<Tri> boundaryFaces(const TetMesh& mesh);

/// An edge of the boundary surface that is not used by an even number of boundary faces (which a
/// closed surface needs); found = false when every edge is fine.
struct OddEdge {
    bool found = false;
    uint32_t a = 0, b = 0;
    size_t faces = 0;
};
OddEdge findOddBoundaryEdge(const std::vector<Tri>& faces);
/// Largest number of boundary faces sharing one edge (2 for a closed 2-manifold surface).
size_t maxFacesPerEdge(const std::vector<Tri>& faces);

/// n points inside random tets of the mesh (uniform barycentric weights; seeded), for tests and
/// studies that need points inside the domain.
std::vector<dvec3> pointsInTets(const TetMesh& mesh, size_t n, uint32_t seed);

/// Per vertex, the vertices it shares a tet edge with (its one-ring), sorted and unique.
std::vector<std::vector<uint32_t>> vertexRings(const TetMesh& mesh);

/// Renumbers the points in Morton (Z-) order of their positions and the tets in that of their
/// centroids, so that what is near in space is near in memory: the GPU's gathers of one octree
/// leaf's samples then touch few cache lines (lavapipe's caches are the CPU's). The tets' indices
/// and, when given, per-point rings (lists of point indices) follow.
void sortSpatially(TetMesh& mesh, std::vector<std::vector<uint32_t>>* rings = nullptr);

/// Median over all points of the distance to the nearest other point (0 for fewer than 2 points).
double medianNearestNeighbourDistance(const std::vector<dvec3>& points);

/// What validate() found and did (for `vmls mesh info`).
struct ValidationReport {
    size_t inverted = 0;      // reoriented by swapping two vertices
    size_t boundaryFaces = 0;
};

/// Checks a mesh just read or generated; throws Error naming mesh.file and the problem: no
/// points, cells expected but no tets (expectCells), NaN/Inf coordinates or values (which point),
/// a value count that differs from the point count, tet indices out of range (which tet and
/// corner), duplicate points (count and the first pair), zero-volume tets relative to the mean
/// volume (count and the first), a face in more than two tets, a boundary edge in an odd number of
/// boundary faces. Inverted tets are fixed (two vertices swapped) and counted, with one warning
/// line on stderr.
ValidationReport validate(TetMesh& mesh, bool expectCells);

/// Summary statistics of a mesh for reports.
struct MeshStats {
    size_t points = 0, tets = 0, boundaryFaces = 0;
    Box box;
    double minValue = 0, maxValue = 0;
    double minVolume = 0, meanVolume = 0, maxVolume = 0, totalVolume = 0;  // signed
    size_t negativeVolume = 0, zeroVolume = 0;
    double minRadiusEdge = 0, meanRadiusEdge = 0, maxRadiusEdge = 0;  // circumradius / min edge
    double medianNN = 0;
};
MeshStats computeStats(const TetMesh& mesh);

/// Radius-edge ratio of a tet (circumradius over shortest edge; sqrt(6)/4 ~ 0.61 for a regular
/// tet, infinite for a flat one).
double radiusEdgeRatio(const dvec3& a, const dvec3& b, const dvec3& c, const dvec3& d);

}  // namespace vmls
