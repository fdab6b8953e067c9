// What one rank of a data-parallel render holds: its brick's samples and the ghost samples whose
// support reaches into it, with its own neighbour structure (a grid's index window, or an octree
// over the held samples); the value ranges of empty-space skipping stay the whole data's (they
// are small, and the spans are cut to the brick: render/scene_renderer SpanClip);
// a mesh's hull is cut to the triangles reaching the brick (its depth at the brick's entry
// comes from the other ranks' crossings).
// Where the file cannot be read in parts, one rank reads it and sends every rank its brick
// (src/distributed/distributed_render prepareByOneReader).
#pragma once

#include <cstddef>
#include <memory>

#include "distributed/decomposition.h"
#include "hull/hull.h"
#include "points/octree.h"
#include "points/point_set.h"
#include "render/scene_renderer.h"
#include "scene/prepared_scene.h"
#include "volume/regular_grid.h"

namespace vmls {

struct BrickVolume {
    RegularGrid grid;  // a grid's brick: its cells' samples and the ghost layers around them
    PointSet points;   // scattered samples (mesh vertices, points): those reaching the brick
    RedundantOctree octree;  // over the points' supports, or (tet_linear) over tetBalls
    TetTexels tets;          // tet_linear: the tets reaching the brick (indices into points) and
                             // the whole mesh's vertex gradients at their vertices
    PointSet tetBalls;       // and their bounding ellipsoids (TetLinear::balls)
    bool irregular = false;
    size_t samples = 0;  // held, ghosts included
    size_t ghosts = 0;   // held samples outside the brick (a grid: outside its cells' corners)
    Box held;            // the held samples' box
    bool hulled = false;  // the data has a hull and this brick holds its part (SpanClip; else
                          // the renderer takes the whole data's)
    std::shared_ptr<const Hull> hull;  // the part: null where no triangle reaches the brick

    /// Nothing to render: no held sample (every ray is transparent here).
    bool empty() const { return samples == 0; }
    /// The renderer's inputs over `global`'s settings, tables' range, hull and value ranges.
    RenderInputs renderInputs(const Prepared& global) const;
};

/// The samples [lo, hi] (inclusive) a grid's brick holds: its cells' corners and, with `ghosts`,
/// the layers that `margin` (world) and the support need around them, within the grid.
void brickSampleBox(const RegularGrid& whole, const Brick& b, double margin, double support,
                    bool ghosts, glm::uvec3& lo, glm::uvec3& hi);

/// A grid's brick from its samples [lo, hi] read alone (`part`, at its place in the grid).
BrickVolume gridBrick(RegularGrid part, const Brick& b);

/// The samples of brick `b` of `global`'s volume and, with `ghosts`, those within `margin`
/// (world: the longest interval a ray takes past a face, SpanClip) plus one support of it.
/// Throws Error for what a brick cannot hold (tet_linear without ghosts).
BrickVolume makeBrickVolume(const Prepared& global, const Brick& b, double margin, bool ghosts);

/// makeBrickVolume without the octree: the samples alone (what the reading rank sends).
BrickVolume selectBrickSamples(const Prepared& global, const Brick& b, double margin, bool ghosts);
/// The same from a grid (b's cells in its indices) or points: the whole volume's or a brick's
/// that holds b and its ghosts (a rank's, split further); `support` of the grid's window.
BrickVolume selectBrickSamples(const RegularGrid* grid, const PointSet* points, double support,
                               const Brick& b, double margin, bool ghosts);

/// tet_linear: the tets of a mesh (its vertices, their tets and the tets' bounding ellipsoids
/// `balls`: the whole mesh's or a brick's that holds b and its margin) whose ball reaches b
/// widened by `margin`, with their vertices and those vertices' gradients.
BrickVolume selectBrickTets(const PointSet& vertices, const TetTexels& tets, const PointSet& balls,
                            const Brick& b, double margin);

/// An irregular brick's octree over its held samples (tet_linear: its tets' ellipsoids) in the
/// whole data's root cube (its leaves are the whole tree's); nothing for a grid or an empty
/// brick.
void buildBrickOctree(BrickVolume& v, const dvec3& rootLo, double rootSize, uint32_t subcells);

/// The octree a brick's octree takes its root cube from: the points' (MLS) or the tets'
/// (tet_linear).
const RedundantOctree& rootOctree(const IrregularVolume& v);

/// The part of `whole` a brick holds: the triangles reaching its reach (SpanClip brickReach)
/// widened by hullPartMargin, for `clip` (the brick's own box, the domain and the step).
std::unique_ptr<Hull> brickHullPart(const HullSurface& whole, const SpanClip& clip);

}  // namespace vmls
