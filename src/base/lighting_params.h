// The [lighting] section: two-sided Blinn-Phong on the normalized gradient of the reconstruction,
// preintegrated along intervals (Lum, Wilson and Ma 2004).
#pragma once

#include <vector>

#include "core/math.h"

namespace vmls {

/// [[lighting.lights]]: a directional light (white).
struct DirectionalLight {
    dvec3 direction{0.0, 0.0, -1.0};  // direction the light travels (world), non-zero
    double intensity = 1.0;           // scales its diffuse and specular terms, >= 0

    /// The unit vector from a point towards the light.
    dvec3 towards() const { return -glm::normalize(direction); }
};

/// [lighting].
struct LightingParams {
    bool enabled = false;
    double ambient = 0.2;    // >= 0
    double diffuse = 0.7;    // >= 0
    double specular = 0.3;   // >= 0, white highlights
    double shininess = 32.0; // > 0
    bool headlight = true;   // a light shining along each ray
    std::vector<DirectionalLight> lights;
};

}  // namespace vmls
