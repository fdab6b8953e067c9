// Data larger than one binding on one device: the volume rendered brick after brick (each with
// its ghosts, built, rendered and freed in turn) and the bricks' images composited front to back
// on the host, as the ranks of a data-parallel render are (docs/distributed.md).
#pragma once

#include <cstddef>

#include "base/camera.h"
#include "base/rendering.h"
#include "gpu/vulkan_context.h"
#include "preint/preint_table.h"
#include "scene/prepared_scene.h"

namespace vmls {

/// The largest texel-buffer array the volume needs on the GPU (octree references, nodes or
/// samples; a grid's samples count per part of its VMLS_VOLUME_PARTS), in elements.
size_t largestVolumeArray(const Prepared& p);

/// Renders `p` on `ctx`: at once when every array of the volume fits `elementLimit` texels (0:
/// the device's maxTexelBufferElements), else in as few bricks as make each brick's arrays fit
/// (at least `minBricks`). Throws Error when the validation layer reported anything, a ray did
/// not finish, or no split makes the bricks fit.
Rendering renderFitting(const GpuContext& ctx, const Prepared& p, const PreintTables& tables,
                        const CameraBasis& camera, size_t elementLimit = 0, int minBricks = 1);

}  // namespace vmls
