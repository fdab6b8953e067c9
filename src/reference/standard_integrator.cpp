// The standard scheme on the CPU, making the same decisions as shaders/raycast_standard.comp.
#include "reference/standard_integrator.h"

#include <cmath>

namespace vmls {

RayResult integrateStandard(const Field& field, const PreintTables& tables,
                            const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir,
                            const SkipMask* skip) {
    const double opacityCutoff = settings.integration.opacityCutoff;
    RayResult out;
    const double unit = field.unit;
    const double stepWorld = settings.integration.standardStep() * unit;
    dvec4 acc(0.0);
    // Each span inside the domain on its own: samples at k*step from the eye, the first and last
    // intervals clipped by the span's ends.
    for (const dvec2& span : field.spans(eye, dir)) {
    if (acc.w >= opacityCutoff) break;
    const double tExit = span.y;
    // The last sample k*step inside the transparent stretch at t (t itself when there is none or
    // it holds no sample after t); tExit when the stretch reaches the exit.
    auto leap = [&](double t) {
        double tb = transparentRunEnd(*skip, eye, dir, t, tExit);
        if (tb >= tExit) return tExit;
        double kb = std::floor(tb / stepWorld);
        if (kb * stepWorld > tb) kb -= 1.0;
        return kb * stepWorld > t ? kb * stepWorld : t;
    };
    double tEnter = span.x;
    if (skip) {
        tEnter = leap(span.x);
        if (tEnter >= tExit) continue;  // transparent throughout
    }
    FieldSample m = field.evaluate(eye + tEnter * dir);
    out.evaluations++;
    out.fallbacks += m.fallback ? 1 : 0;
    double t = tEnter;
    double sPrev = m.value;
    dvec2 kPrev = shadeFactors(settings, m.gradient, dir);
    uint64_t k = uint64_t(std::floor(tEnter / stepWorld)) + 1;
    if (double(k) * stepWorld <= tEnter) ++k;
    bool first = true;  // the interval from the entry (the GPU's first pass makes no leap in it)
    while (true) {
        double tNext = std::min(double(k) * stepWorld, tExit);
        bool leapt = false;
        if (skip && !first) {
            double tl = leap(t);
            if (tl >= tExit) break;
            if (tl >= tNext) {
                k = uint64_t(std::llround(tl / stepWorld));
                tNext = tl;
                leapt = true;
            }
        }
        first = false;
        m = field.evaluate(eye + tNext * dir);
        out.evaluations++;
        out.fallbacks += m.fallback ? 1 : 0;
        const double r = (tNext - t) / unit;
        dvec2 shading = shadeFactors(settings, m.gradient, dir);
        if (!leapt)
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
