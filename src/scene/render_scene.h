// A prepared scene rendered on a Vulkan device, as vmls render and the Python module do it: one
// context, one SceneRenderer, and the checks that turn a validation message or a ray cut short
// into an error.
#pragma once

#include "base/camera.h"
#include "base/rendering.h"
#include "gpu/vulkan_context.h"
#include "preint/preint_table.h"
#include "scene/prepared_scene.h"

namespace vmls {

/// Throws Error when the validation layer (if enabled) reported anything on `ctx` or a ray of `r`
/// did not finish: the checks every GPU render of a scene ends with.
void checkGpuRendering(const GpuContext& ctx, const Rendering& r);

/// Renders `p` on the device `gpu` picks. Throws Error when the validation layer (if enabled)
/// reported anything or when a ray did not finish.
Rendering renderOnGpu(const Prepared& p, const PreintTables& tables, const CameraBasis& camera,
                      const GpuOptions& gpu);

}  // namespace vmls
