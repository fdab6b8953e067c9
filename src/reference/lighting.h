// Two-sided Blinn-Phong shading factors at a point of a ray (scenes/README.md [lighting]): the
// diffuse factor k_d multiplies the transfer function's colour, the specular k_s adds white. The
// integrators interpolate both linearly along an interval (preintegrated lighting, Lum et al. 2004).
#pragma once

#include <vector>

#include "core/math.h"
#include "io/scene.h"

namespace vmls {

/// Lighting with the lights resolved: directions point towards the lights, normalized.
struct Lighting {
    bool enabled = false;
    bool preintegrated = true;  // false: one normal per interval (its back end), for comparison
    double ambient = 0.2, diffuse = 0.7, specular = 0.3, shininess = 32.0;
    bool headlight = true;
    std::vector<dvec4> lights;  // xyz = unit vector towards the light, w = intensity
    double gradientFloor = 0.0; // |grad f| (per world unit) below which the normal is undefined
};

/// Lighting of a scene; gradientFloor = 1e-6 * (range width) per length unit.
Lighting makeLighting(const LightingDesc& desc, dvec2 range, double unit);

/// Shading factors (k_d, k_s) at a point with MLS gradient `gradient` (world units) on a ray of
/// unit direction `dir`. Unlit: (1, 0). Vanishing gradient: (ambient + diffuse, 0).
dvec2 shadeFactors(const Lighting& lighting, const dvec3& gradient, const dvec3& dir);

}  // namespace vmls
