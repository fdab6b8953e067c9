// One GPU render of a prepared scene, with its validation and completeness checks.
#include "scene/render_scene.h"

#include "core/error.h"
#include "render/scene_renderer.h"

namespace vmls {

void checkGpuRendering(const GpuContext& ctx, const Rendering& r) {
    if (ctx.validation().errors + ctx.validation().warnings > 0)
        fail("the Vulkan validation layer reported ", ctx.validation().errors.load(),
             " errors and ", ctx.validation().warnings.load(), " warnings");
    if (r.stats.unfinishedRays > 0)
        fail(r.stats.unfinishedRays, " rays did not finish within ", r.stats.passes,
             " passes; this is a bug, please report it");
}

}  // namespace vmls
