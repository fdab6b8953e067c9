// The GPU renderer of a whole scene: a regular grid, or scattered samples whose rays integrate
// over the spans the hull kernel finds inside the mesh (or over the points' box).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "base/camera.h"
#include "base/integrator_settings.h"
#include "base/reconstruction_params.h"
#include "base/rendering.h"
#include "hull/hull.h"
#include "points/octree.h"
#include "points/point_set.h"
#include "render/hull_gpu.h"
#include "render/renderer.h"
#include "volume/regular_grid.h"

namespace vmls {

/// The samples a SceneRenderer draws (all referred to, not copied; they must outlive it): a
/// regular grid by its index window, or scattered samples through an octree.
struct RenderVolume {
    const RegularGrid* grid = nullptr;        // a regular grid, or
    const PointSet* points = nullptr;         // scattered samples (mesh vertices, points)
    const RedundantOctree* octree = nullptr;  // over them (tet_linear: over the tets)
    const TetTexels* tets = nullptr;          // method = "tet_linear": the tets and normals
    const Hull* hull = nullptr;               // rays integrate inside it; without, over box
    const ValueRangeGrid* ranges = nullptr;   // empty-space skipping (with skip_empty), or none
    Box box;
};

/// Everything a SceneRenderer needs besides the tables.
struct RenderInputs {
    RenderVolume volume;
    ReconstructionParams reconstruction;
    IntegratorSettings settings;
};

/// A brick of a data-parallel render (src/distributed): each ray integrates only over its spans
/// (inside the hull, or the domain box) within the brick's own box. Every cut inside a span is
/// moved to the first sample k*step from the eye at or beyond the face, so the bricks of one ray
/// hold whole intervals of the one-process ray, end to end (the brick's ghosts cover the step
/// past its faces).
struct SpanClip {
    Box domain;   // the whole data's box (rays without a hull integrate over it)
    Box own;      // this brick; the bricks tile the domain
    double step;  // world: the scheme's longest interval (tables' first length x unit)
    // The hull is this brick's part (the triangles reaching the brick and `step` beyond;
    // RenderVolume::hull, null where none does). Its crossings alone cannot tell inside from
    // outside, so every rank sums, per pixel, leaving minus entering over the crossings in its
    // own stretch of the ray (its brick, far faces at infinity: the stretches tile the ray) and
    // `depthAtEntry` returns the depth at the stretch's start, the sum over the stretches
    // behind it and its own (src/distributed exchanges them). Null: the hull is whole.
    std::function<std::vector<int32_t>(const std::vector<int32_t>&)> depthAtEntry;
};

/// The k*step sample at or beyond t, as the ray casters place samples (float k x float step).
double sampleAtOrBeyond(double t, double step);

/// A brick's box with its faces on the domain's boundary out at infinity: the bricks then tile
/// space, and every point of a ray lies in one brick's stretch.
Box brickReach(const SpanClip& clip);

/// How far past its reach a brick's part of the hull must go (the step a ray's last interval
/// takes past a face, and rounding): the part holds the triangles reaching
/// brickReach +- this margin, and the hull pass keeps their crossings there.
double hullPartMargin(const SpanClip& clip);

/// A brick's part of the hull: the crossings of every pixel's ray within its reach and margin
/// (the GPU hull pass), and per ray the sum of leaving minus entering over those in its own
/// stretch (what SpanClip::depthAtEntry is given).
HullGpuResult hullPartHits(HullGpu& hull, const CameraBasis& camera, const SpanClip& clip);
std::vector<int32_t> stretchCrossings(const HullGpuResult& hits, const CameraBasis& camera,
                                      const SpanClip& clip);

/// The spans of one ray cut to a brick by the rule of SpanClip.
std::vector<dvec2> clipSpans(const std::vector<dvec2>& spans, const SpanClip& clip,
                             const dvec3& eye, const dvec3& dir);

class SceneRenderer {
public:
    SceneRenderer(const GpuContext& ctx, const RenderInputs& inputs, const PreintTables& tables);
    ~SceneRenderer();
    /// The stats' renderMs includes the hull pass; their hullMs is that part.
    Rendering render(const CameraBasis& camera);
    Renderer& renderer() { return *m_renderer; }
    /// Rays integrate only inside a brick (data-parallel rendering); none: everywhere.
    void setSpanClip(std::optional<SpanClip> clip) { m_clip = std::move(clip); }
    /// See Renderer::setRows (image-parallel rendering).
    void setRows(uint32_t first, uint32_t count) { m_renderer->setRows(first, count); }
    /// See Renderer::reloadTables.
    void reloadTables() { m_renderer->reloadTables(); }
    /// Compiles the pipelines the first render would (the window builds an edited scene's
    /// renderer on a worker thread, so that the frame loop does not wait for the compile).
    void prepareKernels();

private:
    std::unique_ptr<Renderer> m_renderer;
    std::unique_ptr<HullGpu> m_hull;
    double m_hullMs = 0.0;
    std::optional<SpanClip> m_clip;
};

}  // namespace vmls
