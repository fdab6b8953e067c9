// One GPU render of a prepared scene, with its validation and completeness checks.
#include "scene/render_scene.h"

#include "core/error.h"
#include "render/scene_renderer.h"

namespace vmls {

Rendering renderOnGpu(const Prepared& p, const PreintTables& tables, const CameraBasis& camera,
                      const GpuOptions& gpu) {
    GpuContext ctx(gpu);
    SceneRenderer renderer(ctx, p.renderInputs(), tables);
    Rendering rendering = renderer.render(camera);
    const RenderStats& stats = rendering.stats;
    if (ctx.validation().errors + ctx.validation().warnings > 0)
        fail("the Vulkan validation layer reported ", ctx.validation().errors.load(),
             " errors and ", ctx.validation().warnings.load(), " warnings");
    if (stats.unfinishedRays > 0)
        fail(stats.unfinishedRays, " rays did not finish within ", stats.passes,
             " passes; this is a bug, please report it");
    return rendering;
}

}  // namespace vmls
