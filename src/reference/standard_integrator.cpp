// The standard scheme on the CPU, making the same decisions as shaders/raycast_standard.comp.
#include "reference/standard_integrator.h"

#include <cmath>

namespace vmls {

RayResult integrateStandard(const Field& field, const PreintTables& tables,
                            const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir) {
    const double opacityCutoff = settings.integration.opacityCutoff;
    RayResult out;
    const double unit = field.unit;
    const double stepWorld = settings.integration.standardStep() * unit;
    dvec4 acc(0.0);
    // Each span inside the domain on its own: samples at k*step from the eye, the first and last
    // intervals clipped by the span's ends.
    for (const dvec2& span : field.spans(eye, dir)) {
    if (acc.w >= opacityCutoff) break;
    const double tEnter = span.x, tExit = span.y;
    FieldSample m = field.evaluate(eye + tEnter * dir);
    out.evaluations++;
    out.fallbacks += m.fallback ? 1 : 0;
    double t = tEnter;
    double sPrev = m.value;
    dvec2 kPrev = shadeFactors(settings, m.gradient, dir);
    uint64_t k = uint64_t(std::floor(tEnter / stepWorld)) + 1;
    if (double(k) * stepWorld <= tEnter) ++k;
    while (true) {
        double tNext = std::min(double(k) * stepWorld, tExit);
        m = field.evaluate(eye + tNext * dir);
        out.evaluations++;
        out.fallbacks += m.fallback ? 1 : 0;
        const double r = (tNext - t) / unit;
        dvec2 shading = shadeFactors(settings, m.gradient, dir);
        acc = compose(acc, settings.lighting.enabled
                               ? tables.lookupLengthShaded(sPrev, m.value, r,
                                                           intervalShading(settings, kPrev, shading))
                               : tables.lookupLength(sPrev, m.value, r));
        t = tNext;
        sPrev = m.value;
        kPrev = shading;
        ++k;
        if (acc.w >= opacityCutoff || t >= tExit) break;
    }
    }
    out.color = acc;
    return out;
}

}  // namespace vmls
