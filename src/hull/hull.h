// The hull of irregular data (Sec. 5): a closed, outward-oriented triangle surface (the boundary
// faces of a tet mesh), a BVH over its triangles flattened for the GPU, and the CPU reference of
// every interval along a ray that lies inside the surface, with watertight ray-triangle tests.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"

namespace vmls {

/// A closed triangle surface; triangles wind counter-clockwise seen from outside (outward normal
/// (v1 - v0) x (v2 - v0)).
struct HullSurface {
    std::vector<dvec3> vertices;
    std::vector<glm::uvec3> triangles;
};

/// Throws Error naming the first problem (`what` names the source, e.g. a file): empty, an index
/// out of range, a degenerate or non-finite triangle, an open edge, a non-manifold edge, an
/// inconsistently oriented edge, or an inward orientation (negative enclosed volume).
void validateHullSurface(const HullSurface& surface, const std::string& what = "hull surface");

/// Root-to-leaf edges of a BVH at most: the builder splits evenly where the SAH would go deeper.
constexpr uint32_t kHullMaxDepth = 32;

/// Whether a surface is the boundary of `box`: each triangle lies in one of the box's faces (to
/// 1e-9 of its diagonal), and the surface, taken as closed and outward, encloses the box's volume
/// (pieces of the box's boundary that make a closed surface once over are all of it). A mesh
/// whose hull this is needs no hull pass: the box's ray ranges are its spans.
bool isBoxBoundary(const HullSurface& surface, const Box& box);

/// One BVH node as the builder keeps it, in depth-first order; children of an inner node are
/// (index + 1, right).
struct BvhNode {
    Box box;             // padded so float ray-box tests are conservative
    uint32_t index = 0;  // inner: right child; leaf: first entry of Hull::triangleOrder
    uint32_t count = 0;  // 0 for an inner node, else triangles in the leaf (<= 4)
    uint32_t miss = 0;   // the node after this one's subtree: where a walk goes on when it
                         // misses the box or has tested the leaf (0 past the last node)
};

/// The flattened BVH as GPU buffers: texel arrays with no pointers (shaders/shared/hull_layout.h).
struct HullGpuData {
    std::vector<glm::uvec4> nodes;  // VMLS_HULL_NODE_TEXELS per node: hullNodeTexel0, 1
    std::vector<vec4> triangles;    // VMLS_HULL_TRIANGLE_TEXELS per triangle in leaf order: v0,
                                    // v1, v2 (w unused)
    size_t bytes() const { return nodes.size() * sizeof(glm::uvec4) + triangles.size() * sizeof(vec4); }
};

struct HullBuildStats {
    double validateMs = 0.0;
    double buildMs = 0.0;  // BVH construction (SAH), excluding validation and flattening
    uint32_t nodes = 0, leaves = 0, depth = 0;
    size_t gpuBytes = 0;
};

/// A validated surface with its BVH.
class Hull {
public:
    /// Validates (see validateHullSurface) and builds the BVH; `what` names the source in errors.
    explicit Hull(HullSurface surface, const std::string& what = "hull surface");
    /// The triangles of `whole` (a validated surface) whose box overlaps `region`, with their
    /// BVH: a brick's part of a hull, an open surface (not validated again); null when no
    /// triangle reaches the region.
    static std::unique_ptr<Hull> part(const HullSurface& whole, const Box& region);

    const HullSurface& surface() const { return m_surface; }
    const std::vector<BvhNode>& nodes() const { return m_nodes; }
    /// Triangle indices in leaf order (leaves reference contiguous ranges).
    const std::vector<uint32_t>& triangleOrder() const { return m_order; }
    const HullBuildStats& stats() const { return m_stats; }
    Box bounds() const { return m_nodes.front().box; }

    /// The BVH and triangles in the GPU layout of shaders/shared/hull_layout.h, in coordinates
    /// relative to `origin` (subtracted in double, so float keeps its digits far from 0).
    HullGpuData gpuData(const dvec3& origin = dvec3(0.0)) const;

private:
    Hull() = default;
    void build(const std::string& what);  // the BVH over m_surface
    HullSurface m_surface;
    std::vector<BvhNode> m_nodes;
    std::vector<uint32_t> m_order;
    HullBuildStats m_stats;
};

/// One crossing of a ray with the surface.
struct HullHit {
    double t = 0.0;
    bool entering = false;
    uint32_t triangle = 0;
};

struct Interval {
    double tIn = 0.0, tOut = 0.0;
};

/// Every triangle the ray crosses at t >= 0 (watertight test, double precision), sorted by t.
/// `dir` need not be normalized; t is in units of |dir|.
std::vector<HullHit> hullHits(const Hull& hull, const dvec3& origin, const dvec3& dir);

/// The same hits by testing every triangle (no BVH), for tests.
std::vector<HullHit> hullHitsBruteForce(const HullSurface& surface, const dvec3& origin,
                                        const dvec3& dir);

/// Turns sorted hits into the intervals inside the surface: zero-length intervals dropped,
/// touching ones merged; if the origin is inside, the first starts at 0.
std::vector<Interval> pairHits(const std::vector<HullHit>& hits);

/// Every interval [t_in, t_out] (t >= 0) of the ray inside the surface, in ray order.
std::vector<Interval> hullIntervals(const Hull& hull, const dvec3& origin, const dvec3& dir);

/// The watertight ray-triangle test (Woop, Benthin, Wald 2013) for one triangle; true on a hit
/// with t >= 0. Exposed for tests.
struct RaySpace {
    int kx = 0, ky = 1, kz = 2;
    double sx = 0.0, sy = 0.0, sz = 1.0;
    dvec3 origin{0.0};
};
RaySpace makeRaySpace(const dvec3& origin, const dvec3& dir);
bool intersectTriangle(const RaySpace& ray, const dvec3& v0, const dvec3& v1, const dvec3& v2,
                       double& t, bool& entering);

}  // namespace vmls
