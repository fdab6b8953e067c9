// The window's camera: eye and target moved by orbit, pan and zoom, as a scene camera (base/camera.h)
// so that a frame renders exactly as `vmls render` does with the same camera.
#pragma once

#include <algorithm>
#include <cmath>

#include "base/camera.h"

namespace vmls {

class OrbitCamera {
public:
    /// `initial` must have its eye and target resolved (see resolveCamera).
    explicit OrbitCamera(const CameraParams& initial) : m_initial(initial), m_desc(initial) {}

    void reset() { m_desc = m_initial; }
    /// The camera as a scene's [camera] (what vmls view saves).
    const CameraParams& desc() const { return m_desc; }

    /// Rotates the eye about the world up axis through the target by `yaw` and about the camera's
    /// right axis by `pitch` (radians), keeping the eye off the up axis.
    void orbit(double yaw, double pitch) {
        if (yaw == 0.0 && pitch == 0.0) return;  // leaves the eye bit-exact
        dvec3 up = glm::normalize(m_desc.up);
        dvec3 offset = rotate(*m_desc.eye - *m_desc.target, up, yaw);
        dvec3 right = glm::normalize(glm::cross(-offset, up));
        double angle = std::acos(std::clamp(glm::dot(glm::normalize(offset), up), -1.0, 1.0));
        double limit = 0.02;  // radians kept from the poles
        // A positive pitch turns the offset away from up: the new angle to up is angle + pitch.
        pitch = std::clamp(pitch, limit - angle, 3.14159265358979 - limit - angle);
        offset = rotate(offset, right, pitch);
        m_desc.eye = *m_desc.target + offset;
    }

    /// Moves eye and target in the image plane by (dx, dy) in units of the image height.
    void pan(double dx, double dy) {
        CameraBasis b = makeCameraBasis(m_desc);
        double scale = 2.0 * glm::length(*m_desc.eye - *m_desc.target) * b.tanHalfFov;
        dvec3 shift = (-dx * b.right + dy * b.up) * scale;
        m_desc.eye = *m_desc.eye + shift;
        m_desc.target = *m_desc.target + shift;
    }

    /// Scales the eye's distance to the target by `factor` (< 1 moves closer).
    void zoom(double factor) {
        m_desc.eye = *m_desc.target + (*m_desc.eye - *m_desc.target) * factor;
    }

    /// The camera at a width x height image; the vertical field of view stays.
    CameraBasis basis(uint32_t width, uint32_t height) const {
        CameraParams d = m_desc;
        d.width = width;
        d.height = height;
        return makeCameraBasis(d);
    }

private:
    // Rodrigues' rotation of v about the unit axis k by angle a.
    static dvec3 rotate(const dvec3& v, const dvec3& k, double a) {
        return v * std::cos(a) + glm::cross(k, v) * std::sin(a) + k * glm::dot(k, v) * (1.0 - std::cos(a));
    }

    CameraParams m_initial;
    CameraParams m_desc;
};

}  // namespace vmls
