// The adaptive scheme with predicted subdivision on the CPU: the decisions of
// shaders/raycast_predicted.comp, in double. Per span, from its entry:
//  - a piece is the next l_max interval, or the last one clipped by the exit (length r, judged
//    at p0, the finest table level whose length is >= r, its lookups opacity-corrected to r);
//  - the piece's end is evaluated and the piece judged once, as Eq. 17 and 18 judge an interval:
//    C1 = lookup(p0, s_a, s_b), C2 = its halves at p0 + 1 around the cubic Hermite midpoint;
//  - accepted: C2 is composited; split: the piece is cut into sub-intervals of table length
//    l_L, L = predictedLevel(p0, J, rho), their ends evaluated in order and each interval
//    composited as its two Hermite halves at level L + 1 (one lookup at L = J; the last one,
//    clipped, opacity-corrected).
// Transparent stretches are passed as in integrateAdaptive (whole l_max intervals).
#include "reference/predicted_integrator.h"

#include <algorithm>
#include <cmath>

#include "shared/raycast_layout.h"

namespace vmls {
namespace {

struct End {
    double s = 0.0;     // scalar
    double d = 0.0;     // directional derivative along the ray, per unit
    dvec2 k{1.0, 0.0};  // shading factors (k_d, k_s)
};

/// An interval's colour and opacity looked up for a length q times the table's: opacity
/// correction (q = 1 leaves it as it is; the shaded colour scales with alpha like the rest).
dvec4 corrected(const dvec4& c, double q) {
    if (q == 1.0) return c;
    if (q <= 0.0) return dvec4(0.0);
    double alpha = 1.0 - std::pow(std::max(1.0 - c.w, 0.0), q);
    return dvec4(c.w > 1e-12 ? dvec3(c) * (alpha / c.w) : dvec3(c) * q, alpha);
}

}  // namespace

uint32_t predictedLevel(uint32_t p0, uint32_t finest, double rho) {
    rho = std::clamp(rho, 1.0, double(VMLS_PREDICT_MAX_RHO));
    auto more = std::max(1.0, std::ceil(0.5 * std::log2(rho)));
    return std::min(p0 + uint32_t(more), finest);
}

RayResult integratePredicted(const Field& field, const PreintTables& tables,
                             const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir,
                             const SkipMask* skip) {
    const IntegrationParams& adaptive = settings.integration;
    const double cutoff = adaptive.opacityCutoff;
    RayResult out;
    const double unit = field.unit;
    const uint32_t finest = tables.levels() - 1;  // J
    const double lMax = tables.lengths[0];

    auto evaluate = [&](double t) {
        FieldSample m = field.evaluate(eye + t * dir);
        out.evaluations++;
        out.fallbacks += m.fallback ? 1 : 0;
        return End{m.value, glm::dot(m.gradient, dir) * unit, shadeFactors(settings, m.gradient, dir)};
    };
    auto interval = [&](uint32_t j, const End& from, const End& to) {
        if (!settings.lighting.enabled) return tables.lookup(j, from.s, to.s);
        return shade(tables.lookupWeighted(j, from.s, to.s), intervalShading(settings, from.k, to.k));
    };
    // An interval of table level j, length len (units, q times l_j), as its two halves at level
    // j + 1 around the cubic Hermite midpoint (the finer estimate); at j = J one lookup.
    auto refined = [&](uint32_t j, const End& from, const End& to, double len, double q) {
        if (j >= finest) return corrected(interval(finest, from, to), q);
        End mid{0.5 * (from.s + to.s) + 0.125 * (from.d - to.d) * len, 0.0, 0.5 * (from.k + to.k)};
        return compose(corrected(interval(j + 1, from, mid), q), corrected(interval(j + 1, mid, to), q));
    };

    dvec4 acc(0.0);
    bool stopped = false;
    for (const dvec2& span : field.spans(eye, dir)) {
        if (stopped || acc.w >= cutoff) break;
        const double tExit = span.y;
        auto skipWholeIntervals = [&](double t0) {
            return vmls::skipWholeIntervals(*skip, eye, dir, t0, tExit, lMax * unit);
        };
        double tTop = span.x;  // start of the current piece
        double leapChecked = -1.0;
        if (skip) {
            tTop = skipWholeIntervals(span.x);
            leapChecked = tTop;
            if (tTop >= tExit) continue;  // transparent throughout
        }
        End a = evaluate(tTop);
        while (!stopped && acc.w < cutoff) {
            const double remaining = (tExit - tTop) / unit;
            if (remaining <= 1e-5) break;
            if (skip && tTop != leapChecked) {
                double t0 = tTop;
                tTop = skipWholeIntervals(t0);
                leapChecked = tTop;
                if (tTop >= tExit) break;
                if (tTop > t0) {
                    a = evaluate(tTop);
                    continue;
                }
            }
            const bool full = remaining >= lMax * (1.0 - 1e-4);
            const bool toExit = remaining <= lMax * (1.0 + 1e-4);
            const double r = full ? lMax : remaining;
            const double tEnd = toExit ? tExit : tTop + lMax * unit;
            uint32_t p0 = 0;
            if (!full)
                for (uint32_t j = 1; j <= finest; ++j)
                    if (tables.lengths[j] >= r * (1.0 - 1e-4)) p0 = j;
            const double q = full ? 1.0 : r / tables.lengths[p0];
            const End b = evaluate(tEnd);

            const dvec4 c = corrected(interval(p0, a, b), q);
            const dvec4 c2 = refined(p0, a, b, r, q);
            bool split = false;
            double rho = 1.0;
            if (p0 < finest) {
                double diff = glm::length(dvec3(c) - dvec3(c2));
                double norm = glm::length(dvec3(c));
                double missed = (1.0 - acc.w) * diff;
                split = diff > 0.0 && missed >= adaptive.epsilon * norm;
                if (split) rho = norm > 0.0 ? missed / (adaptive.epsilon * norm) : HUGE_VAL;
                split = split || (adaptive.extrema && a.d * b.d < 0.0);
            }
            if (!split) {
                acc = compose(acc, c2);
                a = b;
                tTop = tEnd;
                continue;
            }
            const uint32_t level = predictedLevel(p0, finest, rho);
            const double h = tables.lengths[level];
            const uint64_t m = full ? uint64_t(1) << (level - p0)
                                    : std::max<uint64_t>(2, uint64_t(std::ceil(r / h - 1e-4)));
            const double qLast = full ? 1.0 : std::max(0.0, (r - double(m - 1) * h) / h);
            for (uint64_t i = 1; i < m; ++i) {
                End e = evaluate(tTop + double(i) * h * unit);
                acc = compose(acc, refined(level, a, e, h, 1.0));
                a = e;
                if (acc.w >= cutoff) {
                    stopped = true;
                    break;
                }
            }
            if (stopped) break;
            acc = compose(acc, refined(level, a, b, qLast * h, qLast));
            a = b;
            tTop = tEnd;
        }
    }
    out.color = acc;
    return out;
}

}  // namespace vmls
