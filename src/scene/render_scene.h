// The checks every GPU render of a prepared scene ends with (vmls render, the Python module,
// the bricks of src/distributed): a validation message or a ray cut short is an error.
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

}  // namespace vmls
