// Preintegration tables (Sec. 4.1, 5): for each length l_j, an N x N table over (s_front, s_back)
// of the colour C (Eq. 13, premultiplied) and opacity alpha (Eq. 12) of a segment on which the
// scalar is linear. Entries are computed by fine quadrature with a controlled maximal step.
// Weighted tables split each entry into front- and back-weighted parts for preintegrated lighting
// (Lum, Wilson, Ma 2004): shading factors at the two ends, interpolated linearly along the segment.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "base/integration_params.h"
#include "core/math.h"
#include "preint/transfer_function.h"

namespace vmls {

/// Colour and opacity of one linear segment, by fine quadrature (the reference for the tables).
/// length in sample-spacing units; returns (C.r, C.g, C.b, alpha).
dvec4 integrateSegment(const TransferFunction& tf, double sFront, double sBack, double length,
                       double maxStep);

/// Front- and back-weighted integrals of one linear segment (preintegrated lighting, Lum, Wilson
/// and Ma 2004), u = t / length in [0, 1]: front = (Cf.rgb, Af) = int (c tau T, tau T) (1 - u) dt,
/// back = (Cb.rgb, Ab) = int (c tau T, tau T) u dt. front + back = integrateSegment's (C, alpha).
struct WeightedSegment {
    dvec4 front;
    dvec4 back;
};

/// The front- and back-weighted integrals of a linear segment by fine quadrature (the reference
/// for weighted tables); arguments as integrateSegment.
WeightedSegment integrateSegmentWeighted(const TransferFunction& tf, double sFront, double sBack,
                                         double length, double maxStep);

/// Shading factors at an interval's two ends, interpolated linearly along it: k_d multiplies the
/// colour, k_s is a white specular term added to every channel.
struct ShadeEnds {
    double kdFront = 1, kdBack = 1, ksFront = 0, ksBack = 0;
};

/// Shaded colour and opacity of a table-length interval: k_dF Cf + k_dB Cb + k_sF Af + k_sB Ab,
/// alpha = Af + Ab.
dvec4 shade(const WeightedSegment& w, const ShadeEnds& k);

/// Front-to-back composition of segment b behind segment a (Eq. 14, 15).
inline dvec4 compose(const dvec4& a, const dvec4& b) {
    double t = 1.0 - a.w;
    return {a.x + t * b.x, a.y + t * b.y, a.z + t * b.z, a.w + t * b.w};
}

struct PreintTables {
    uint32_t size = 0;            // N
    dvec2 range{0.0, 1.0};        // scalar range: node k sits at range.x + k*(range.y-range.x)/(N-1)
    std::vector<double> lengths;  // l_j, strictly decreasing, each l_{j+1} = l_j / 2
    bool weighted = false;        // texels hold (front, back) pairs instead of (C, alpha)
    // Unweighted: [(level*N + iBack)*N + iFront] = (C.rgb, alpha). Weighted: two per entry,
    // [((level*N + iBack)*N + iFront)*2 + 0] = (Cf.rgb, Af), [... + 1] = (Cb.rgb, Ab).
    std::vector<vec4> texels;

    uint32_t levels() const { return uint32_t(lengths.size()); }
    const vec4& texel(uint32_t level, uint32_t iFront, uint32_t iBack) const {
        return texels[(size_t(level) * size + iBack) * size + iFront];
    }
    /// part 0 = front (Cf.rgb, Af), 1 = back (Cb.rgb, Ab) of an entry of a weighted table.
    const vec4& texelWeighted(uint32_t level, uint32_t iFront, uint32_t iBack, int part) const {
        return texels[((size_t(level) * size + iBack) * size + iFront) * 2 + size_t(part)];
    }
    /// Bilinear lookup of one level at (sFront, sBack), clamped to range. Mirrors shaders/lib/preint.glsl.
    dvec4 lookup(uint32_t level, double sFront, double sBack) const;
    /// Segment of arbitrary length in (0, lengths[0]] (clipped intervals, Sec. 5): split into table
    /// lengths, largest first, scalar interpolated linearly at split points; a remainder below the
    /// smallest length uses the smallest table with opacity correction. Mirrors the GLSL.
    dvec4 lookupLength(double sFront, double sBack, double length) const;
    /// Bilinear lookup of both parts (weighted tables only): the weights of lookup, applied to
    /// front and back alike.
    WeightedSegment lookupWeighted(uint32_t level, double sFront, double sBack) const;
    /// Shaded segment of arbitrary length r in (0, lengths[0]] (weighted tables only): exactly
    /// lookupLength's decomposition (same threshold 1e-4, same greedy order, same remainder rule),
    /// where each piece from fraction a to b of the segment gets the shading factors interpolated
    /// linearly at a and b (k(a) = (1-a) kFront + a kBack), and the remainder's opacity correction
    /// scales all four integrals by alpha'/alpha (or by k when alpha <= 1e-12).
    dvec4 lookupLengthShaded(double sFront, double sBack, double r, const ShadeEnds& k) const;
};

/// Builds tables for `lengths` (l_0 > l_1 = l_0/2 > ...). maxStep bounds the quadrature step
/// (sample-spacing units). progress(done, total) is called from time to time; may be null.
/// weighted: store front- and back-weighted integrals (two texels per entry) for preintegrated
/// lighting, both from one quadrature pass.
PreintTables buildPreintTables(const TransferFunction& tf, uint32_t size,
                               const std::vector<double>& lengths, double maxStep,
                               const std::function<void(double, double)>& progress = {},
                               bool weighted = false);

/// Lengths a standard-scheme render needs: step, step/2, ..., step/2^(kClipLevels-1).
std::vector<double> standardLengths(double step);
constexpr int kClipLevels = 7;

/// Lengths the adaptive subdivision can use (Sec. 5): l_max * 2^-j for every j with
/// l_max * 2^-j >= l_min (so at least one, at most 13 for l_max/l_min <= 2^12).
std::vector<double> adaptiveLengths(double lMax, double lMin);

/// The preintegration lengths a scheme can use (and nothing more): adaptiveLengths(l_max, l_min)
/// for the adaptive scheme, standardLengths of its step for the standard and truth schemes.
std::vector<double> tableLengths(const IntegrationParams& integration);

}  // namespace vmls
