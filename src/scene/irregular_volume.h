// Irregular data ready to render: a tet mesh, a curvilinear grid or scattered points with their
// MLS supports, the redundant octree over them and, for a mesh, the hull of its boundary faces.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "base/scene.h"
#include "hull/hull.h"
#include "mesh/tet_mesh.h"
#include "points/octree.h"
#include "points/point_set.h"
#include "reference/tet_linear.h"
#include "render/renderer.h"
#include "scene/volume_data.h"
#include "volume/regular_grid.h"

namespace vmls {

/// A tetrahedral mesh or scattered points, ready to render: the samples with their supports, the
/// redundant octree over them and, for a mesh, the hull of its boundary faces.
struct IrregularVolume {
    TetMesh mesh;
    PointSet points;
    SupportStats supports;
    RedundantOctree octree;
    // Tet meshes whose boundary is not their box; scattered points and box-shaped meshes (a
    // tetrahedralized grid box) integrate over the box, exactly and without a hull pass.
    std::unique_ptr<Hull> hull;
    bool hullIsBox = false;  // a mesh whose boundary faces make up its box
    std::unique_ptr<TetLinear> tetLinear;  // method = "tet_linear": point location and normals
    TetTexels tetTexels;                   // and their GPU form
    Box box;
    bool fromGrid = false;  // a regular grid's samples (neighbour_search = "octree")
    // source = "plot3d": the curvilinear grid's size and what its tetrahedralization did.
    struct Curvilinear {
        uvec3 dims{0};
        size_t cells = 0, weldedPoints = 0, blankedPoints = 0, droppedTets = 0;
        double mach = 0.0, reynolds = 0.0;
        size_t blocks = 1, foldedCells = 0, duplicateCells = 0;  // cells left out
    };
    std::optional<Curvilinear> curvilinear;
    double hullMs = 0.0;  // boundary extraction, validation and BVH build
    size_t boundaryFaces = 0;

    /// The spans of a ray inside the domain (CPU, double precision).
    std::vector<dvec2> spans(const dvec3& eye, const dvec3& dir) const;
};

/// A tet mesh's boundary faces (those of one tet) over the vertices they use, not validated.
HullSurface meshBoundary(const TetMesh& mesh);

/// The mesh, curvilinear grid or points of `data` (irregular), translated by scene.volume, with
/// the supports and octree of scene.reconstruction (and tet_linear's tets). Throws Error naming
/// the data's file.
std::shared_ptr<IrregularVolume> buildIrregular(const Scene& scene, VolumeData data);

/// A regular grid's samples as scattered ones with the octree over them, each with the ball of
/// radius support x the smallest spacing (the index window's support for isotropic spacing).
std::shared_ptr<IrregularVolume> gridSamples(const Scene& scene, const RegularGrid& grid);

}  // namespace vmls
