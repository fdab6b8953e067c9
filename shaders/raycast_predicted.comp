#version 460
// One pass of the adaptive scheme with predicted subdivision (src/reference/predicted_integrator.h,
// which it mirrors decision for decision): l_max pieces from each span's entry (the last one
// clipped by the exit), each judged once by Eq. 17 and 18 after its end is evaluated; an accepted
// piece is composited as its two Hermite halves, a split one is cut into 2^L equal sub-intervals
// of a table length whose ends are evaluated in order, L predicted from how far Eq. 17 missed,
// each composited as its Hermite halves too.
//
// Shaped for lavapipe, where the lanes of a subgroup run every side of a branch: one loop trip
// is one MLS evaluation by every live lane (what it is for — a span's or leap's start, a piece's
// end, a sub-interval's end — only changes where it is), then four table lookups whose levels
// and ends are selected per lane (judging a piece takes three, finishing a sub-interval two or
// four). No stack, no nested judging loop: the state is a handful of registers.
//
// Empty-space skipping as raycast_adaptive.comp: at a piece's start inside a transparent stretch
// of macrocells the whole l_max intervals inside it are passed, and the next one starts with an
// evaluation of its start.
#extension GL_GOOGLE_include_directive : require

#include "lib/bindings.glsl"
#include "lib/camera.glsl"
#include "lib/reconstruct.glsl"
#include "lib/preint.glsl"
#include "lib/shading.glsl"
#include "lib/skip.glsl"
#include "lib/counters.glsl"
#include "lib/band.glsl"

layout(std430, set = 0, binding = VMLS_BINDING_RAYS) buffer Rays { PredictedRayState rays[]; };

// An interval's colour and opacity for q times its table length (opacity correction).
vec4 corrected(vec4 c, float q) {
    if (q == 1.0) return c;
    if (q <= 0.0) return vec4(0.0);
    float alpha = 1.0 - pow(max(1.0 - c.a, 0.0), q);
    return vec4(c.a > 1e-12 ? c.rgb * (alpha / c.a) : c.rgb * q, alpha);
}

// As predictedLevel (src/reference/predicted_integrator.h).
int predictedLevel(int p0, int finest, float rho) {
    rho = clamp(rho, 1.0, VMLS_PREDICT_MAX_RHO);
    return min(p0 + max(1, int(ceil(0.5 * log2(rho)))), finest);
}

void main() {
    uvec2 pixel;
    uint index;  // within the tile
    if (!bandRay(pixel, index)) return;
    // A finished ray (or one the host found no span for) reads one word, not its state.
    if (rays[index].info.x == VMLS_RAY_DONE) return;
    PredictedRayState ray = rays[index];

    vec3 eye = viewParams.eye.xyz;
    vec3 dir = cameraRayDirection(pixel);
    float unit = params.eye.w;
    float lMax = params.tableRange.z;
    float cutoff = params.tableRange.w;
    int finest = int(params.tableInfo.y) - 1;
    float epsilon = params.adaptive.y;
    bool extrema = params.adaptive.z != 0.0;
    float period = lMax * unit;

    vec4 acc = ray.color;
    vec4 segment = ray.segment;
    vec2 a = ray.ends.xy, b = ray.ends.zw;    // (scalar, derivative) at the start and the end
    vec2 ak = ray.shade.xy, bk = ray.shade.zw;  // shading factors there
    uint evaluations = ray.info.z, fallbacks = ray.info.w;
    uint sub = ray.steps.x, subs = ray.steps.y;
    int p0 = int(ray.steps.z & 0xffffu), level = int(ray.steps.z >> 16u);
    uint phase = ray.steps.w;
    uint spanIndex = ray.span.x;
    float skipped = uintBitsToFloat(ray.span.y), entered = uintBitsToFloat(ray.span.z);
    float leapChecked = ray.info.x == VMLS_RAY_START ? -1.0 : uintBitsToFloat(ray.span.w);
    bool done = false;

    for (uint it = 0u; it < params.tableInfo.z && !done; ++it) {
        // A span to enter: its leading transparent l_max intervals are passed, its start is
        // evaluated below (a span transparent throughout takes this trip and no evaluation).
        if (phase == VMLS_PHASE_SPAN) {
            vec2 next;
            if (!raySpan(pixel, spanIndex, eye, dir, next)) {
                done = true;
                break;
            }
            spanIndex += 1u;
            entered += next.y - next.x;
            segment.xy = next;
            if (kSkip != 0) {
                segment.x = skipWholeIntervals(eye, dir, next.x, next.y, period);
                skipped += segment.x - next.x;
                leapChecked = segment.x;
            }
            if (segment.x < segment.y) phase = VMLS_PHASE_ENTRY;
        }
        if (phase == VMLS_PHASE_SPAN) continue;
        float tEval = phase == VMLS_PHASE_ENTRY ? segment.x
                    : phase == VMLS_PHASE_END   ? segment.z
                                                : segment.x + float(sub) * ldexp(lMax, -level) * unit;

        // The one MLS evaluation of this trip, reached by all lanes together.
        MlsResult m = reconstruct(eye + tEval * dir);
        evaluations += 1u;
        fallbacks += m.fallback ? 1u : 0u;
        vec2 e = vec2(m.value, dot(m.gradient, dir) * unit);
        vec2 ek = shadeFactors(m.gradient, dir);

        // Four lookups per trip. The interval [a, e] refined: its two halves around the cubic
        // Hermite midpoint one level finer (one lookup at level J) -- judging, the piece (level
        // p0, length r, opacity-corrected by q); else the sub-interval (level L, length l_L).
        // Judging also C1, the piece in one lookup; the last sub-interval also [e, b] refined,
        // for what is left of the piece (q_last l_L).
        bool judging = phase == VMLS_PHASE_END;
        float r = segment.w;
        bool full = r >= lMax * (1.0 - 1e-4);
        float q = full ? 1.0 : r / ldexp(lMax, -p0);
        bool lastSub = !judging && sub + 1u >= subs;
        float h = ldexp(lMax, -level);
        float qLast = full ? 1.0 : max(0.0, (r - float(subs - 1u) * h) / h);

        int jA = judging ? p0 : level;
        float qA = judging ? q : 1.0;
        bool fineA = jA < finest;
        float midA = 0.5 * (a.x + e.x) + 0.125 * (a.y - e.y) * (judging ? r : h);
        vec2 kMidA = 0.5 * (ak + ek);
        vec4 h1 = corrected(intervalLookup(min(jA + 1, finest), a.x, fineA ? midA : e.x, ak,
                                           fineA ? kMidA : ek), qA);
        vec4 h2 = corrected(intervalLookup(min(jA + 1, finest), midA, e.x, kMidA, ek), qA);
        vec4 refinedA = fineA ? composeFrontToBack(h1, h2) : h1;

        bool fineB = level < finest;
        float midB = 0.5 * (e.x + b.x) + 0.125 * (e.y - b.y) * qLast * h;
        vec2 kMidB = 0.5 * (ek + bk);
        int jB = min(level + 1, finest);
        vec4 c1 = corrected(intervalLookup(judging ? p0 : jB, judging ? a.x : e.x,
                                           judging ? e.x : fineB ? midB : b.x, judging ? ak : ek,
                                           judging ? ek : fineB ? kMidB : bk),
                            judging ? q : qLast);
        vec4 h4 = corrected(intervalLookup(jB, midB, b.x, kMidB, bk), qLast);
        vec4 refinedB = fineB ? composeFrontToBack(c1, h4) : c1;

        bool pieceDone = false;
        if (phase == VMLS_PHASE_ENTRY) {
            a = e;
            ak = ek;
        } else if (judging) {
            b = e;
            bk = ek;
            vec4 halves = refinedA;
            bool split = false;
            float rho = 1.0;
            if (p0 < finest) {
                float diff = length(c1.rgb - halves.rgb);
                float norm = length(c1.rgb);
                float missed = (1.0 - acc.a) * diff;
                split = diff > 0.0 && missed >= epsilon * norm;
                if (split) rho = norm > 0.0 ? missed / (epsilon * norm) : VMLS_PREDICT_MAX_RHO;
                split = split || (extrema && a.y * b.y < 0.0);
            }
            if (split) {
                level = predictedLevel(p0, finest, rho);
                h = ldexp(lMax, -level);
                subs = full ? 1u << uint(level - p0) : max(2u, uint(ceil(r / h - 1e-4)));
                sub = 1u;
                phase = VMLS_PHASE_SUB;
            } else {
                acc = composeFrontToBack(acc, halves);
                pieceDone = true;
            }
        } else {
            acc = composeFrontToBack(acc, refinedA);
            a = e;
            ak = ek;
            sub += 1u;
            if (lastSub && acc.a < cutoff) {
                acc = composeFrontToBack(acc, refinedB);
                pieceDone = true;
            }
        }
        if (acc.a >= cutoff) {
            done = true;
            break;
        }
        if (pieceDone) {
            a = b;
            ak = bk;
            segment.x = segment.z;
        }
        if (!pieceDone && phase != VMLS_PHASE_ENTRY) continue;

        // At a piece's start: the span's end, a leap over transparent l_max intervals (its start
        // then evaluated next), or the next piece, whose end is evaluated next.
        float remaining = (segment.y - segment.x) / unit;
        if (remaining <= 1e-5) {
            phase = VMLS_PHASE_SPAN;
            continue;
        }
        if (kSkip != 0 && segment.x != leapChecked) {
            float t0 = segment.x;
            segment.x = skipWholeIntervals(eye, dir, t0, segment.y, period);
            skipped += segment.x - t0;
            leapChecked = segment.x;
            if (segment.x >= segment.y) {
                phase = VMLS_PHASE_SPAN;
                continue;
            }
            if (segment.x > t0) {
                phase = VMLS_PHASE_ENTRY;
                continue;
            }
        }
        bool fullNext = remaining >= lMax * (1.0 - 1e-4);
        bool toExit = remaining <= lMax * (1.0 + 1e-4);
        segment.z = toExit ? segment.y : segment.x + lMax * unit;
        segment.w = fullNext ? lMax : remaining;
        p0 = 0;
        for (int j = 1; j <= finest && !fullNext; ++j)
            if (ldexp(lMax, -j) >= remaining * (1.0 - 1e-4)) p0 = j;
        phase = VMLS_PHASE_END;
    }
    ray.color = acc;
    ray.segment = segment;
    ray.ends = vec4(a, b);
    ray.shade = vec4(ak, bk);
    ray.info = uvec4(done ? VMLS_RAY_DONE : VMLS_RAY_LIVE, 0u, evaluations, fallbacks);
    ray.steps = uvec4(sub, subs, uint(p0) | uint(level) << 16u, phase);
    ray.span = uvec4(spanIndex, floatBitsToUint(skipped), floatBitsToUint(entered),
                     floatBitsToUint(leapChecked));
    rays[index] = ray;
    countPass(done);
}
