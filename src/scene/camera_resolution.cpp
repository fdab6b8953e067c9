// Default eye and target around the volume's box, and the camera checks that need both.
#include "scene/camera_resolution.h"

#include <cmath>

#include "core/error.h"
#include "core/format_vec.h"

namespace vmls {

void resolveCamera(CameraParams& camera, const Box& box) {
    if (!camera.target) camera.target = 0.5 * (box.lo + box.hi);
    if (!camera.eye) {
        const double halfDiagonal = 0.5 * glm::length(box.hi - box.lo);
        const double d = 1.1 * halfDiagonal / std::sin(glm::radians(camera.fov) / 2.0);
        camera.eye = *camera.target + d * glm::normalize(dvec3(1.0, -1.6, 0.8));
    }
    const dvec3 forward = *camera.target - *camera.eye;
    if (forward == dvec3(0.0))
        fail("[camera] eye and target must differ (both are ", formatVec(*camera.eye), ")");
    if (camera.up == dvec3(0.0)) fail("[camera] up must not be zero");
    if (glm::length(glm::cross(glm::normalize(forward), glm::normalize(camera.up))) < 1e-6)
        fail("[camera] up = ", formatVec(camera.up),
             " is parallel to the view direction target - eye = ", formatVec(forward),
             "; choose another up");
}

}  // namespace vmls
