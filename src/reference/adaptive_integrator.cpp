// The adaptive scheme on the CPU. The segment inside the box is cut into l_max intervals from the
// entry point. The last, clipped one (length r < l_max) has its end evaluated once and is then cut
// into table lengths, largest first, whose ends in between take the linear interpolation of the
// clipped interval's end values (as PreintTables::lookupLength does) until the piece is to be
// split: then its end is evaluated for real first and the piece judged again. Below l_J a tail
// remains, looked up at level J with opacity correction. Each interval of table level j then goes
// through these decisions, in order:
//  - C1 = lookup(j, s_a, s_b) (Eq. 16);
//  - C2 = C(a, m) then C(m, b) at level j + 1 (the subdivided formulas), with the midpoint value
//    predicted from the ends' values and directional derivatives (cubic Hermite), so that the test
//    itself costs no MLS evaluation: a linear field is predicted exactly, and a constant transfer
//    function gives C1 = C2, so such intervals are never split and cost one evaluation each;
//  - split when (1 - alpha) |C1 - C2| >= eps |C1| with |C1 - C2| > 0 (Eq. 17; |C1| = 0 splits
//    exactly when C2 is not 0 too), or when D_v f(a) D_v f(b) < 0 (Eq. 18, 19), while j < J
//    (l_max 2^-J is the shortest table length >= l_min);
//  - a split evaluates the true midpoint once; the halves reuse it and the ends;
//  - an accepted interval composites C2 (the finer estimate; C1 at the last level) front to back,
//    the left half is finished before the right one is judged, with alpha of its start known.
#include "reference/adaptive_integrator.h"

#include <cmath>

#include "shared/raycast_layout.h"

namespace vmls {
namespace {

struct End {
    double s;        // scalar
    double d;        // directional derivative along the ray, per unit
    uint32_t level;  // table level of the interval that ends here; J + 1 marks the tail
    dvec2 k{1.0, 0.0};  // shading factors (k_d, k_s) there
};

End lerpEnd(const End& a, const End& b, double u) {
    return {a.s + (b.s - a.s) * u, a.d + (b.d - a.d) * u, 0, a.k + (b.k - a.k) * u};
}

}  // namespace

RayResult integrateAdaptive(const Field& field, const PreintTables& tables,
                            const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir,
                            const SkipMask* skip) {
    const IntegrationParams& adaptive = settings.integration;
    RayResult out;
    const double unit = field.unit;
    const uint32_t finest = tables.levels() - 1;  // J
    const uint32_t tail = finest + 1;
    const double lMax = tables.lengths[0];
    const double lFinest = tables.lengths[finest];

    auto evaluate = [&](double t) {
        FieldSample m = field.evaluate(eye + t * dir);
        out.evaluations++;
        out.fallbacks += m.fallback ? 1 : 0;
        return End{m.value, glm::dot(m.gradient, dir) * unit, 0,
                   shadeFactors(settings, m.gradient, dir)};
    };
    // Colour and opacity of a table-length interval of level j from a to b.
    auto interval = [&](uint32_t j, const End& from, const End& to) {
        if (!settings.lighting.enabled) return tables.lookup(j, from.s, to.s);
        return shade(tables.lookupWeighted(j, from.s, to.s), intervalShading(settings, from.k, to.k));
    };

    dvec4 acc(0.0);
    // Each span inside the domain on its own, from its entry point, with the opacity carried on.
    for (const dvec2& span : field.spans(eye, dir)) {
    if (acc.w >= adaptive.opacityCutoff) break;
    const double tExit = span.y;
    // The start of the first l_max interval from t0 not wholly inside a transparent stretch.
    auto skipWholeIntervals = [&](double t0) {
        return vmls::skipWholeIntervals(*skip, eye, dir, t0, tExit, lMax * unit);
    };
    double tEnter = span.x;
    double leapChecked = -1.0;  // where the last leap ended: none is tried there again
    if (skip) {
        tEnter = skipWholeIntervals(span.x);
        leapChecked = tEnter;
        if (tEnter >= tExit) continue;  // transparent throughout
    }
    End a = evaluate(tEnter);  // start of the current interval
    End stack[VMLS_MAX_LEVELS];
    int n = 0;
    double tTop = tEnter;   // start of the current piece (an l_max interval or a clipped part)
    uint32_t piece = 0;     // its table level (tail for the tail)
    bool toExit = false;    // it ends at the exit
    bool virtualEnd = false;  // its end value is interpolated, not evaluated
    uint64_t offset = 0;    // position inside it, in units of l_J
    bool clipped = false;   // the last l_max interval, clipped by the exit, has begun
    double tClip = 0.0, rClip = 0.0;
    End clipStart{}, clipEnd{};
    while (true) {
        if (n == 0) {
            double remaining = (tExit - tTop) / unit;
            if (remaining <= 1e-5 || acc.w >= adaptive.opacityCutoff) break;
            offset = 0;
            if (skip && !clipped && tTop != leapChecked) {
                // The l_max intervals wholly inside a transparent stretch are passed, and the
                // next one's start is evaluated.
                double t0 = tTop;
                tTop = skipWholeIntervals(t0);
                leapChecked = tTop;
                if (tTop >= tExit) break;  // the span is finished
                if (tTop > t0) {
                    a = evaluate(tTop);
                    continue;
                }
            }
            if (!clipped && remaining >= lMax * (1.0 - 1e-4)) {
                toExit = remaining <= lMax * (1.0 + 1e-4);
                piece = 0;
                virtualEnd = false;
                End b = evaluate(toExit ? tExit : tTop + lMax * unit);
                b.level = 0;
                stack[n++] = b;
            } else {
                if (!clipped) {
                    clipped = true;
                    tClip = tTop;
                    rClip = remaining;
                    clipStart = a;
                    clipEnd = evaluate(tExit);
                }
                // The largest table length that fits; its end interpolated unless it is the exit.
                piece = tail;
                for (uint32_t j = 1; j <= finest; ++j)
                    if (tables.lengths[j] <= remaining * (1.0 + 1e-4)) {
                        piece = j;
                        break;
                    }
                toExit = piece == tail || tables.lengths[piece] >= remaining * (1.0 - 1e-4);
                virtualEnd = !toExit;
                End b = clipEnd;
                if (!toExit)
                    b = lerpEnd(clipStart, clipEnd,
                                (tTop + tables.lengths[piece] * unit - tClip) / (rClip * unit));
                b.level = piece;
                stack[n++] = b;
            }
        }
        End& top = stack[n - 1];
        const uint32_t j = top.level;
        dvec4 c;
        if (j == tail) {
            // Below the shortest table length: opacity correction of the level-J entry.
            dvec4 p = interval(finest, a, top);
            double k = (tExit - tTop) / unit / lFinest;
            double alpha = 1.0 - std::pow(1.0 - p.w, k);
            c = dvec4(p.w > 1e-12 ? dvec3(p) * (alpha / p.w) : dvec3(p) * k, alpha);
        } else {
            const double len = tables.lengths[j];
            c = interval(j, a, top);
            if (j < finest) {
                End mid = lerpEnd(a, top, 0.5);  // shading factors: the mean of the ends'
                mid.s = 0.5 * (a.s + top.s) + 0.125 * (a.d - top.d) * len;
                dvec4 c2 = compose(interval(j + 1, a, mid), interval(j + 1, mid, top));
                double diff = glm::length(dvec3(c) - dvec3(c2));
                double norm = glm::length(dvec3(c));
                bool split = diff > 0.0 && (1.0 - acc.w) * diff >= adaptive.epsilon * norm;
                split = split || (adaptive.extrema && a.d * top.d < 0.0);
                if (split && n == 1 && virtualEnd) {
                    // Make the interpolated end of this piece real before splitting it.
                    End b = evaluate(tTop + tables.lengths[piece] * unit);
                    b.level = top.level;
                    top = b;
                    virtualEnd = false;
                    continue;
                }
                if (split) {
                    uint64_t half = uint64_t(1) << (finest - j - 1);
                    End m = evaluate(tTop + double(offset + half) * lFinest * unit);
                    top.level = j + 1;
                    m.level = j + 1;
                    stack[n++] = m;
                    continue;
                }
                c = c2;
            }
        }
        acc = compose(acc, c);
        if (j != tail) offset += uint64_t(1) << (finest - j);
        a = top;
        --n;
        if (n == 0) tTop = toExit ? tExit : tTop + tables.lengths[piece] * unit;
        if (acc.w >= adaptive.opacityCutoff) break;
    }
    }
    out.color = acc;
    return out;
}

}  // namespace vmls
