// The GPU renderer of a whole scene: a regular grid, or scattered samples whose rays integrate
// over the spans the hull kernel finds inside the mesh (or over the points' box).
#pragma once

#include <memory>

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

class SceneRenderer {
public:
    SceneRenderer(const GpuContext& ctx, const RenderInputs& inputs, const PreintTables& tables);
    ~SceneRenderer();
    /// renderMs includes the hull pass; hullMs is that part.
    Rendering render(const CameraBasis& camera);
    double hullMs() const { return m_hullMs; }
    Renderer& renderer() { return *m_renderer; }
    /// See Renderer::reloadTables.
    void reloadTables() { m_renderer->reloadTables(); }
    /// Compiles the pipelines the first render would (the window builds an edited scene's
    /// renderer on a worker thread, so that the frame loop does not wait for the compile).
    void prepareKernels();

private:
    std::unique_ptr<Renderer> m_renderer;
    std::unique_ptr<HullGpu> m_hull;
    double m_hullMs = 0.0;
};

}  // namespace vmls
