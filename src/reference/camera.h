// The camera model of scenes/README.md: one ray per pixel from the eye (shared by the CPU reference
// and the GPU parameters, which shaders/lib/camera.glsl evaluates the same way).
#pragma once

#include "core/math.h"
#include "io/scene.h"

namespace vmls {

struct CameraBasis {
    dvec3 eye{0.0};
    dvec3 forward{0.0, 1.0, 0.0};  // f = normalize(target - eye)
    dvec3 right{1.0, 0.0, 0.0};    // r = normalize(f x up)
    dvec3 up{0.0, 0.0, 1.0};       // u = r x f
    double tanHalfFov = 0.0;
    double aspect = 1.0;  // W / H
    uint32_t width = 1, height = 1;

    /// Direction of the ray through pixel (i, j), i from the left, j from the top.
    dvec3 rayDirection(uint32_t i, uint32_t j) const {
        double sx = (2.0 * (i + 0.5) / width - 1.0) * tanHalfFov * aspect;
        double sy = (1.0 - 2.0 * (j + 0.5) / height) * tanHalfFov;
        return glm::normalize(forward + sx * right + sy * up);
    }
};

/// Basis of a camera whose eye and target are set (see resolveCamera).
inline CameraBasis makeCameraBasis(const CameraDesc& c) {
    CameraBasis b;
    b.eye = *c.eye;
    b.forward = glm::normalize(*c.target - *c.eye);
    b.right = glm::normalize(glm::cross(b.forward, c.up));
    b.up = glm::cross(b.right, b.forward);
    b.tanHalfFov = std::tan(glm::radians(c.fov) * 0.5);
    b.width = c.width;
    b.height = c.height;
    b.aspect = double(c.width) / double(c.height);
    return b;
}

}  // namespace vmls
