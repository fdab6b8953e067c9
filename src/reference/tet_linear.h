// The piecewise-linear reference reconstruction of a tetrahedral mesh (method = "tet_linear",
// the paper's Figure 6 comparison, after Marmitt & Slusallek): the value is the barycentric
// interpolation of the tet that holds the point; the gradient (shading normal, and the adaptive
// scheme's directional derivative) is the barycentric interpolation of vertex gradients, each the
// solid-angle-weighted mean of the constant gradients of the tets around the vertex. The tet that
// holds a point is found through a redundant octree over the tets' circumellipsoids.
#pragma once

#include <vector>

#include "mesh/tet_mesh.h"
#include "points/octree.h"
#include "points/point_set.h"
#include "reference/reconstruction.h"

namespace vmls {

struct TetLinear {
    const TetMesh* mesh = nullptr;
    std::vector<dvec3> vertexGradients;  // world units
    PointSet balls;         // per tet: centroid, the ball around its vertices and the Steiner
                            // circumellipsoid (metrics) the octree uses
    RedundantOctree octree;  // over the ellipsoids: a leaf lists every tet that may hold its points

    /// Builds for `mesh` (which must outlive it). Throws Error for a mesh without tets.
    static TetLinear build(const TetMesh& mesh);

    /// Value and gradient at x; fallback = true where no tet holds x (outside the mesh, or a
    /// point that rounding put just outside): the tet of the leaf's list nearest to holding it.
    FieldSample evaluate(const dvec3& x) const;
};

/// Barycentric coordinates of x in tet (a, b, c, d).
dvec4 barycentric(const dvec3& a, const dvec3& b, const dvec3& c, const dvec3& d, const dvec3& x);

}  // namespace vmls
