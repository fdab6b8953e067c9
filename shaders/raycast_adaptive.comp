#version 460
// One pass of the adaptive preintegration scheme (Sec. 4.2, 4.3): l_max intervals from the entry
// point, split while Eq. 17 or Eq. 18 asks, left half first, down to l_min; the clipped last
// interval is cut into table lengths. The stack of pending interval ends lives in the ray's state
// buffer, so a pass can stop between any two steps and the next pass resumes there.
//
// Shaped for lavapipe, where the lanes of a subgroup run every side of a branch: each loop
// iteration first judges intervals with plain table lookups (no composed-length lookup anywhere in
// the loop) until one needs an MLS evaluation, then makes that one evaluation at a single call
// site. Mirrors src/reference/adaptive_integrator.cpp decision for decision (see the comment there).
//
// Empty-space skipping keeps the l_max intervals where they were: at the start of an l_max
// interval inside a transparent stretch of macrocells, the intervals that lie wholly inside it
// (they compose to nothing, however they would be split) are passed, and the interval after them
// starts with an evaluation of its start.
#extension GL_GOOGLE_include_directive : require

#include "lib/bindings.glsl"
#include "lib/camera.glsl"
#include "lib/reconstruct.glsl"
#include "lib/preint.glsl"
#include "lib/shading.glsl"
#include "lib/skip.glsl"
#include "lib/counters.glsl"
#include "lib/band.glsl"

layout(std430, set = 0, binding = VMLS_BINDING_RAYS) buffer Rays { AdaptiveRayState rays[]; };

void main() {
    uvec2 pixel;
    uint index;  // within the tile
    if (!bandRay(pixel, index)) return;
    uint state = rays[index].info.x;
    if (state == VMLS_RAY_DONE) return;

    vec3 eye = viewParams.eye.xyz;
    vec3 dir = cameraRayDirection(pixel);
    float unit = params.eye.w;
    float lMax = params.tableRange.z;
    float cutoff = params.tableRange.w;
    int finest = int(params.tableInfo.y) - 1;
    int tail = finest + 1;
    float lFinest = ldexp(lMax, -finest);
    float epsilon = params.adaptive.y;
    bool extrema = params.adaptive.z != 0.0;

    vec4 acc = vec4(0.0);
    vec4 segment = vec4(0.0);  // see AdaptiveRayState
    vec4 start = vec4(0.0);
    vec4 clipEnd = vec4(0.0);
    vec4 shade = vec4(1.0, 0.0, 1.0, 0.0);  // see AdaptiveRayState
    uint offset = 0u, evaluations = 0u, fallbacks = 0u, n = 0u;
    int piece = 0;
    bool toExit = false, virtualEnd = false;
    uint spanIndex = 0u;
    float skipped = 0.0, entered = 0.0;  // world lengths leapt over and entered
    float leapChecked = -1.0;  // the l_max interval start where the last leap ended
    float period = lMax * unit;
    if (state == VMLS_RAY_START) {
        acc = rays[index].color;  // transparent, or what lies in front (Renderer::setRayStarts)
        vec2 span;
        bool have = raySpan(pixel, 0u, eye, dir, span);
        float tStart = span.x;
        for (uint s = 0u; kSkip != 0 && have && s < uint(VMLS_MAX_SPANS); ++s) {
            tStart = skipWholeIntervals(eye, dir, span.x, span.y, period);
            if (tStart < span.y) break;
            skipped += span.y - span.x;
            entered += span.y - span.x;
            spanIndex += 1u;
            have = raySpan(pixel, spanIndex, eye, dir, span);
            tStart = span.x;
        }
        if (!have) {
            rays[index].info = uvec4(VMLS_RAY_DONE, 0u, 0u, 0u);
            rays[index].span = uvec4(spanIndex, floatBitsToUint(skipped), floatBitsToUint(entered), 0u);
            return;
        }
        skipped += tStart - span.x;
        entered += span.y - span.x;
        leapChecked = tStart;
        segment = vec4(tStart, span.y, 0.0, 0.0);
    } else {
        spanIndex = rays[index].span.x;
        skipped = uintBitsToFloat(rays[index].span.y);
        entered = uintBitsToFloat(rays[index].span.z);
        leapChecked = uintBitsToFloat(rays[index].span.w);
        acc = rays[index].color;
        segment = rays[index].segment;
        start = rays[index].start;
        clipEnd = rays[index].clipEnd;
        shade = rays[index].shade;
        offset = rays[index].info.y;
        evaluations = rays[index].info.z;
        fallbacks = rays[index].info.w;
        uvec4 depth = rays[index].depth;
        n = depth.x;
        piece = int(depth.y);
        toExit = depth.z != 0u;
        virtualEnd = depth.w != 0u;
    }

    // What the next MLS evaluation is for; a leap over transparent macrocells comes first (at an
    // l_max interval's start, or at a span's entry, whose start is then evaluated).
    const uint kNone = 0u, kEntry = 1u, kEnd = 2u, kClipEnd = 3u, kRealize = 4u, kMid = 5u;
    const uint kLeap = 6u, kLeapEntry = 7u;
    bool done = false;
    for (uint it = 0u; it < params.tableInfo.z && !done; ++it) {
        uint kind = kNone;
        float tEval = segment.x;
        int j = 0;
        if (state == VMLS_RAY_START && it == 0u) kind = kEntry;
        // Judge intervals (table lookups only) until one needs an MLS evaluation or the ray ends;
        // each judged interval is accepted, or asks for one evaluation and ends the judging.
        for (uint judged = 0u; kind == kNone && judged < VMLS_ADAPTIVE_MAX_JUDGED; ++judged) {
            if (n == 0u) {
                float remaining = (segment.y - segment.x) / unit;
                if (acc.a >= cutoff) {
                    done = true;
                    break;
                }
                if (remaining <= 1e-5) {
                    // The span is finished: enter the next one at its entry point, if any.
                    vec2 next;
                    if (!raySpan(pixel, spanIndex + 1u, eye, dir, next)) {
                        done = true;
                        break;
                    }
                    spanIndex += 1u;
                    entered += next.y - next.x;
                    segment = vec4(next, 0.0, 0.0);
                    kind = kSkip != 0 ? kLeapEntry : kEntry;
                    tEval = next.x;
                    break;
                }
                offset = 0u;
                if (kSkip != 0 && segment.w == 0.0 && segment.x != leapChecked &&
                    skipTransparent(skipCell(eye + segment.x * dir))) {
                    kind = kLeap;  // the leap itself is made outside this loop
                    break;
                }
                if (segment.w == 0.0 && remaining >= lMax * (1.0 - 1e-4)) {
                    toExit = remaining <= lMax * (1.0 + 1e-4);
                    piece = 0;
                    virtualEnd = false;
                    kind = kEnd;
                    tEval = toExit ? segment.y : segment.x + lMax * unit;
                    break;
                }
                if (segment.w == 0.0) {
                    // The clipped last interval begins: evaluate the exit once.
                    segment.zw = vec2(segment.x, remaining);
                    start.zw = start.xy;
                    shade.zw = shade.xy;
                    kind = kClipEnd;
                    tEval = segment.y;
                    break;
                }
                // The largest table length that fits; its end interpolated unless it is the exit.
                piece = tail;
                for (int l = 1; l <= finest; ++l) {
                    if (ldexp(lMax, -l) <= remaining * (1.0 + 1e-4)) {
                        piece = l;
                        break;
                    }
                }
                toExit = piece == tail || ldexp(lMax, -piece) >= remaining * (1.0 - 1e-4);
                virtualEnd = !toExit;
                vec2 b = clipEnd.xy;
                vec2 bk = clipEnd.zw;
                if (!toExit) {
                    float u = (segment.x + ldexp(lMax, -piece) * unit - segment.z) / (segment.w * unit);
                    b = mix(start.zw, clipEnd.xy, u);
                    bk = mix(shade.zw, clipEnd.zw, u);
                }
                rays[index].stack[0] = vec4(b, float(piece), 0.0);
                rays[index].stackShade[0] = vec4(bk, 0.0, 0.0);
                n = 1u;
            }
            vec4 top = rays[index].stack[n - 1u];
            vec2 topK = rays[index].stackShade[n - 1u].xy;
            j = int(top.z);
            vec4 c = intervalLookup(min(j, finest), start.x, top.x, shade.xy, topK);
            if (j == tail) {
                // Below the shortest table length: opacity correction of the level-J entry.
                float k = (segment.y - segment.x) / unit / lFinest;
                float alpha = 1.0 - pow(max(1.0 - c.a, 0.0), k);
                c = vec4(c.a > 1e-12 ? c.rgb * (alpha / c.a) : c.rgb * k, alpha);
            } else if (j < finest) {
                float len = ldexp(lMax, -j);
                float sMid = 0.5 * (start.x + top.x) + 0.125 * (start.y - top.y) * len;
                vec2 kHalf = 0.5 * (shade.xy + topK);  // shading factors: the mean of the ends'
                vec4 c2 = composeFrontToBack(intervalLookup(j + 1, start.x, sMid, shade.xy, kHalf),
                                             intervalLookup(j + 1, sMid, top.x, kHalf, topK));
                float diff = length(c.rgb - c2.rgb);
                float norm = length(c.rgb);
                bool split = diff > 0.0 && (1.0 - acc.a) * diff >= epsilon * norm;
                split = split || (extrema && start.y * top.y < 0.0);
                if (split && n == 1u && virtualEnd) {
                    kind = kRealize;  // make the interpolated end of this piece real first
                    tEval = segment.x + ldexp(lMax, -piece) * unit;
                    break;
                }
                if (split) {
                    kind = kMid;
                    tEval = segment.x + float(offset + (1u << uint(finest - j - 1))) * lFinest * unit;
                    break;
                }
                c = c2;
            }
            acc = composeFrontToBack(acc, c);
            if (j != tail) offset += 1u << uint(finest - j);
            start.xy = top.xy;
            shade.xy = topK;
            n -= 1u;
            if (n == 0u) segment.x = toExit ? segment.y : segment.x + ldexp(lMax, -piece) * unit;
            if (acc.a >= cutoff) {
                done = true;
                break;
            }
        }
        if (done || kind == kNone) continue;
        if (kind == kLeap || kind == kLeapEntry) {
            // The l_max intervals wholly inside the transparent stretch are passed; the start of
            // the next one is evaluated (also where nothing was passed at a span's entry).
            float t0 = segment.x;
            segment.x = skipWholeIntervals(eye, dir, t0, segment.y, period);
            skipped += segment.x - t0;
            leapChecked = segment.x;
            if (segment.x >= segment.y) continue;  // transparent to the exit
            if (segment.x == t0 && kind == kLeap) continue;  // nothing to pass: judge on
            kind = kEntry;
            tEval = segment.x;
        }

        // The one MLS evaluation of this iteration, reached by all lanes together.
        MlsResult m = reconstruct(eye + tEval * dir);
        evaluations += 1u;
        fallbacks += m.fallback ? 1u : 0u;
        vec2 e = vec2(m.value, dot(m.gradient, dir) * unit);
        vec2 k = shadeFactors(m.gradient, dir);
        if (kind == kEntry) {
            start.xy = e;
            shade.xy = k;
        } else if (kind == kEnd) {
            rays[index].stack[0] = vec4(e, 0.0, 0.0);
            rays[index].stackShade[0] = vec4(k, 0.0, 0.0);
            n = 1u;
        } else if (kind == kClipEnd) {
            clipEnd = vec4(e, k);
        } else if (kind == kRealize) {
            rays[index].stack[0].xy = e;
            rays[index].stackShade[0].xy = k;
            virtualEnd = false;
        } else {
            rays[index].stack[n - 1u].z = float(j + 1);
            rays[index].stack[n] = vec4(e, float(j + 1), 0.0);
            rays[index].stackShade[n] = vec4(k, 0.0, 0.0);
            n += 1u;
        }
    }
    rays[index].color = acc;
    rays[index].segment = segment;
    rays[index].start = start;
    rays[index].clipEnd = clipEnd;
    rays[index].shade = shade;
    rays[index].info = uvec4(done ? VMLS_RAY_DONE : VMLS_RAY_LIVE, offset, evaluations, fallbacks);
    rays[index].depth = uvec4(n, uint(piece), toExit ? 1u : 0u, virtualEnd ? 1u : 0u);
    rays[index].span = uvec4(spanIndex, floatBitsToUint(skipped), floatBitsToUint(entered),
                             floatBitsToUint(leapChecked));
    countPass(done);
}
