// The adaptive scheme on the CPU. The decisions, in order, for the interval [a, b] at level j
// (length len = r0 * 2^-j, r0 = l_max or the clipped last interval):
//  - C1 = lookup(j, s_a, s_b) (Eq. 16);
//  - C2 = C(a, m) then C(m, b) at level j + 1 (the subdivided formulas), with the midpoint value
//    predicted from the ends' values and directional derivatives (cubic Hermite), so that the test
//    itself costs no MLS evaluation: a linear field is predicted exactly, and a constant transfer
//    function gives C1 = C2, so such intervals are never split and cost one evaluation each;
//  - split when (1 - alpha) |C1 - C2| >= eps |C1| with |C1 - C2| > 0 (Eq. 17; |C1| = 0 splits
//    exactly when C2 is not 0 too), or when D_v f(a) D_v f(b) < 0 (Eq. 18, 19), while len/2 >= l_min;
//  - a split evaluates the true midpoint once; the halves reuse it and the ends;
//  - an accepted interval composites C2 (the finer estimate; C1 at the last level) front to back,
//    the left half is finished before the right one is judged, with alpha of its start known.
#include "reference/adaptive_integrator.h"

#include <cmath>

namespace vmls {
namespace {

constexpr int kMaxLevels = 13;  // l_max / l_min <= 2^12

struct End {
    double s;      // scalar
    double d;      // directional derivative along the ray, per unit
    uint32_t level;  // level of the interval that ends here
};

}  // namespace

dvec4 intervalLookup(const PreintTables& tables, bool full, uint32_t level, double sFront,
                     double sBack, double length) {
    return full ? tables.lookup(level, sFront, sBack) : tables.lookupLength(sFront, sBack, length);
}

RayResult integrateAdaptive(const RegularGrid& grid, const MlsGridParams& mls,
                            const PreintTables& tables, const AdaptiveSettings& settings,
                            const dvec3& eye, const dvec3& dir) {
    RayResult out;
    double tEnter, tExit;
    if (!intersectBox(grid.box(), eye, dir, tEnter, tExit)) return out;
    const double unit = grid.unit();
    const uint32_t finest = tables.levels() - 1;  // J
    const double lMax = tables.lengths[0];

    auto evaluate = [&](double t) {
        MlsSample m = mlsGrid(grid, mls, eye + t * dir);
        out.evaluations++;
        out.fallbacks += m.fallback ? 1 : 0;
        return std::pair<double, double>(m.value, glm::dot(m.gradient, dir) * unit);
    };

    auto [sA, dA] = evaluate(tEnter);
    End stack[kMaxLevels];
    int n = 0;
    double tTop = tEnter;  // start of the current l_max interval (world)
    double r0 = 0.0;       // its length (units)
    bool full = true;
    uint64_t offset = 0;   // position inside it, in units of r0 * 2^-J
    dvec4 acc(0.0);
    while (true) {
        if (n == 0) {
            // A new l_max interval, the last one clipped to the exit.
            double remaining = (tExit - tTop) / unit;
            if (remaining <= 1e-5 || acc.w >= settings.opacityCutoff) break;
            full = remaining >= lMax * (1.0 - 1e-4);
            r0 = full ? lMax : remaining;
            offset = 0;
            auto [sB, dB] = evaluate(full ? tTop + lMax * unit : tExit);
            stack[n++] = {sB, dB, 0};
        }
        End& top = stack[n - 1];
        const uint32_t j = top.level;
        const double len = std::ldexp(r0, -int(j));
        dvec4 c = intervalLookup(tables, full, j, sA, top.s, len);
        const bool canSplit = j < finest && (full || 0.5 * len >= settings.lMin);
        if (canSplit) {
            double sMid = 0.5 * (sA + top.s) + 0.125 * (dA - top.d) * len;
            dvec4 c2 = compose(intervalLookup(tables, full, j + 1, sA, sMid, 0.5 * len),
                               intervalLookup(tables, full, j + 1, sMid, top.s, 0.5 * len));
            double diff = glm::length(dvec3(c) - dvec3(c2));
            double norm = glm::length(dvec3(c));
            bool split = diff > 0.0 && (1.0 - acc.w) * diff >= settings.epsilon * norm;
            split = split || (settings.extrema && dA * top.d < 0.0);
            if (split) {
                uint64_t half = uint64_t(1) << (finest - j - 1);
                double tMid = tTop + double(offset + half) * std::ldexp(r0, -int(finest)) * unit;
                auto [sM, dM] = evaluate(tMid);
                top.level = j + 1;
                stack[n++] = {sM, dM, j + 1};
                continue;
            }
            c = c2;
        }
        acc = compose(acc, c);
        offset += uint64_t(1) << (finest - j);
        sA = top.s;
        dA = top.d;
        --n;
        if (n == 0) tTop = full ? tTop + lMax * unit : tExit;
        if (acc.w >= settings.opacityCutoff) break;
    }
    out.color = acc;
    return out;
}

}  // namespace vmls
