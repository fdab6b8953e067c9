// Blinn-Phong factors, mirrored by shaders/lib/shading.glsl.
#include "reference/lighting.h"

#include <cmath>

#include "core/error.h"

namespace vmls {

Lighting makeLighting(const LightingDesc& desc, dvec2 range, double unit) {
    Lighting l;
    l.enabled = desc.enabled;
    l.ambient = desc.ambient;
    l.diffuse = desc.diffuse;
    l.specular = desc.specular;
    l.shininess = desc.shininess;
    l.headlight = desc.headlight;
    for (const DirectionalLight& d : desc.lights) {
        if (glm::length(d.direction) == 0.0) fail("[[lighting.lights]] direction must not be zero");
        l.lights.emplace_back(-glm::normalize(d.direction), d.intensity);
    }
    l.gradientFloor = 1e-6 * (range.y - range.x) / unit;
    return l;
}

dvec2 shadeFactors(const Lighting& lighting, const dvec3& gradient, const dvec3& dir) {
    if (!lighting.enabled) return {1.0, 0.0};
    double g = glm::length(gradient);
    if (!(g >= lighting.gradientFloor) || g == 0.0) return {lighting.ambient + lighting.diffuse, 0.0};
    dvec3 n = gradient / g;
    dvec3 v = -dir;
    double kd = lighting.ambient, ks = 0.0;
    if (lighting.headlight) {
        double nl = std::abs(glm::dot(n, v));  // l = h = v
        kd += lighting.diffuse * nl;
        ks += lighting.specular * std::pow(nl, lighting.shininess);
    }
    for (const dvec4& light : lighting.lights) {
        dvec3 l(light);
        kd += light.w * lighting.diffuse * std::abs(glm::dot(n, l));
        dvec3 half = l + v;
        double len = glm::length(half);
        if (len > 1e-12)
            ks += light.w * lighting.specular * std::pow(std::abs(glm::dot(n, half / len)), lighting.shininess);
    }
    return {kd, ks};
}

}  // namespace vmls
