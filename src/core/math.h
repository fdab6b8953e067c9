// Math aliases over GLM used by the host code: double precision for the CPU reference,
// float for buffers shared with the GPU.
#pragma once

#include <utility>

#include <glm/glm.hpp>

namespace vmls {

using glm::dvec2;
using glm::dvec3;
using glm::dvec4;
using glm::ivec3;
using glm::uvec3;
using glm::vec2;
using glm::vec3;
using glm::vec4;

/// Axis-aligned box in world space.
struct Box {
    dvec3 lo{0.0};
    dvec3 hi{0.0};
};

/// Ray-box slab test; returns false when the ray misses. t is along the (normalized) direction.
inline bool intersectBox(const Box& box, const dvec3& origin, const dvec3& dir, double& tNear,
                         double& tFar) {
    tNear = 0.0;
    tFar = 1e300;
    for (int a = 0; a < 3; ++a) {
        if (dir[a] == 0.0) {
            if (origin[a] < box.lo[a] || origin[a] > box.hi[a]) return false;
            continue;
        }
        double inv = 1.0 / dir[a];
        double t0 = (box.lo[a] - origin[a]) * inv;
        double t1 = (box.hi[a] - origin[a]) * inv;
        if (t0 > t1) std::swap(t0, t1);
        tNear = t0 > tNear ? t0 : tNear;
        tFar = t1 < tFar ? t1 : tFar;
    }
    return tNear < tFar;
}

}  // namespace vmls
