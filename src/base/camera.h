// The camera of scenes/README.md: the [camera] section, and the basis that gives one ray per
// pixel from the eye (the CPU reference and the GPU parameters, which shaders/lib/camera.glsl
// evaluates the same way).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "core/math.h"

namespace vmls {

/// [camera]: pinhole camera; see scenes/README.md for the exact ray formula.
struct CameraParams {
    std::optional<dvec3> eye;     // world position; default: derived from the volume box
    std::optional<dvec3> target;  // world position looked at; default: box centre
    dvec3 up{0.0, 0.0, 1.0};      // world up hint
    double fov = 30.0;            // vertical field of view, degrees, in (0, 180)
    uint32_t width = 512;         // pixels, > 0
    uint32_t height = 512;        // pixels, > 0
};

/// The rays of a camera whose eye and target are known.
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

/// Basis of a camera whose eye and target are set (the scene layer's resolveCamera sets them).
inline CameraBasis makeCameraBasis(const CameraParams& c) {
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
