// The scene's camera made concrete: a missing eye or target derived from the volume's box.
#pragma once

#include "base/camera.h"
#include "core/math.h"

namespace vmls {

/// Fills a missing camera target with the box centre and a missing eye with
/// target + d * normalize(1, -1.6, 0.8), d = 1.1 * (half box diagonal) / sin(fov/2);
/// throws Error when eye == target or up is parallel to the view direction.
void resolveCamera(CameraParams& camera, const Box& box);

}  // namespace vmls
