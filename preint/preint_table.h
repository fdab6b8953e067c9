// Preintegration tables (Sec. 4.1, 5): for each length l_j, an N x N table over (s_front, s_back)
// of the colour C (Eq. 13, premultiplied) and opacity alpha (Eq. 12) of a segment on which the
// scalar is linear. Entries are computed by fine quadrature with a controlled maximal step.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/math.h"
#include "preint/transfer_function.h"

namespace vmls {

/// Colour and opacity of one linear segment, by fine quadrature (the reference for the tables).
/// length in sample-spacing units; returns (C.r, C.g, C.b, alpha).
dvec4 integrateSegment(const TransferFunction& tf, double sFront, double sBack, double length,
                       double maxStep);

/// Front-to-back composition of segment b behind segment a (Eq. 14, 15).
inline dvec4 compose(const dvec4& a, const dvec4& b) {
    double t = 1.0 - a.w;
    return {a.x + t * b.x, a.y + t * b.y, a.z + t * b.z, a.w + t * b.w};
}

struct PreintTables {
    uint32_t size = 0;            // N
    dvec2 range{0.0, 1.0};        // scalar range: node k sits at range.x + k*(range.y-range.x)/(N-1)
    std::vector<double> lengths;  // l_j, strictly decreasing, each l_{j+1} = l_j / 2
    std::vector<vec4> texels;     // [(level*N + iBack)*N + iFront] = (C.rgb, alpha)

    uint32_t levels() const { return uint32_t(lengths.size()); }
    const vec4& texel(uint32_t level, uint32_t iFront, uint32_t iBack) const {
        return texels[(size_t(level) * size + iBack) * size + iFront];
    }
    /// Bilinear lookup of one level at (sFront, sBack), clamped to range. Mirrors shaders/lib/preint.glsl.
    dvec4 lookup(uint32_t level, double sFront, double sBack) const;
    /// Segment of arbitrary length in (0, lengths[0]] (clipped intervals, Sec. 5): split into table
    /// lengths, largest first, scalar interpolated linearly at split points; a remainder below the
    /// smallest length uses the smallest table with opacity correction. Mirrors the GLSL.
    dvec4 lookupLength(double sFront, double sBack, double length) const;
};

/// Builds tables for `lengths` (l_0 > l_1 = l_0/2 > ...). maxStep bounds the quadrature step
/// (sample-spacing units). progress(done, total) is called from time to time; may be null.
PreintTables buildPreintTables(const TransferFunction& tf, uint32_t size,
                               const std::vector<double>& lengths, double maxStep,
                               const std::function<void(double, double)>& progress = {});

/// Lengths a standard-scheme render needs: step, step/2, ..., step/2^(kClipLevels-1).
std::vector<double> standardLengths(double step);
constexpr int kClipLevels = 7;

/// Lengths the adaptive subdivision can use (Sec. 5): l_max * 2^-j for every j with
/// l_max * 2^-j >= l_min (so at least one, at most 13 for l_max/l_min <= 2^12).
std::vector<double> adaptiveLengths(double lMax, double lMin);

}  // namespace vmls
