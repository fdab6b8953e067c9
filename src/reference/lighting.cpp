// Blinn-Phong factors, mirrored by shaders/lib/shading.glsl.
#include "reference/lighting.h"

#include <cmath>

namespace vmls {

dvec2 shadeFactors(const IntegratorSettings& settings, const dvec3& gradient, const dvec3& dir) {
    const LightingParams& lighting = settings.lighting;
    if (!lighting.enabled) return {1.0, 0.0};
    double g = glm::length(gradient);
    if (!(g >= settings.gradientFloor) || g == 0.0) return {lighting.ambient + lighting.diffuse, 0.0};
    dvec3 n = gradient / g;
    dvec3 v = -dir;
    double kd = lighting.ambient, ks = 0.0;
    if (lighting.headlight) {
        double nl = std::abs(glm::dot(n, v));  // l = h = v
        kd += lighting.diffuse * nl;
        ks += lighting.specular * std::pow(nl, lighting.shininess);
    }
    for (const DirectionalLight& light : lighting.lights) {
        dvec3 l = light.towards();
        kd += light.intensity * lighting.diffuse * std::abs(glm::dot(n, l));
        dvec3 half = l + v;
        double len = glm::length(half);
        if (len > 1e-12)
            ks += light.intensity * lighting.specular *
                  std::pow(std::abs(glm::dot(n, half / len)), lighting.shininess);
    }
    return {kd, ks};
}

}  // namespace vmls
