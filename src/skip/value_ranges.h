// Empty-space skipping: a grid of macrocells over the domain box, each with a range that holds
// every value the reconstruction can take inside it (the samples whose support reaches the cell,
// widened by the reconstruction's overshoot bound), and per transfer function the macrocells where
// every table entry such values can touch is zero. A ray leaps over a stretch of transparent
// macrocells: by continuity the field stays inside their ranges there, so every interval inside
// the stretch composes to nothing, and leaping changes no image (docs/empty_space.md).
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "preint/preint_table.h"

namespace vmls {

/// Macrocells per axis for a box: edge about `edge` (world), between 1 and `maxPerAxis` per axis.
glm::uvec3 macrocellDims(const Box& box, double edge, uint32_t maxPerAxis = 64);

struct ValueRangeGrid {
    Box box;               // the macrocells tile it
    glm::uvec3 dims{1u};   // macrocells per axis
    std::vector<vec2> ranges;  // [lo, hi] per macrocell, index x + dims.x (y + dims.y z); lo > hi:
                               // no sample reaches it (the reconstruction gives 0 there)
    double overshoot = 1.0;    // the bound Lambda applied: values lie in c +- Lambda h, where the
                               // samples reaching the cell span c +- h (1: a convex combination)

    size_t index(const glm::uvec3& c) const { return c.x + size_t(dims.x) * (c.y + size_t(dims.y) * c.z); }
    dvec3 cellSize() const { return (box.hi - box.lo) / dvec3(dims); }
    /// The macrocell holding x, clamped to the grid.
    glm::uvec3 cellOf(const dvec3& x) const;
};

/// Collects, per macrocell, the values of the samples whose support box overlaps it, then widens
/// each range by the overshoot bound.
class ValueRangeBuilder {
public:
    ValueRangeBuilder(const Box& box, const glm::uvec3& dims);
    /// A sample of value f whose support lies inside [lo, hi] (world): every macrocell that box
    /// overlaps (enlarged by 1% of a macrocell against rounding) can see it.
    void add(const dvec3& lo, const dvec3& hi, float f);
    /// Every value of macrocell c comes from samples already added, and the value 0 is possible
    /// (a point no support reaches: the reconstruction's fallback).
    void addZero(const glm::uvec3& c);
    /// The macrocell holding x, clamped to the grid.
    glm::uvec3 cellOf(const dvec3& x) const { return m_grid.cellOf(x); }
    /// c +- (overshoot h + margin) per macrocell, rounded outwards to floats.
    ValueRangeGrid finish(double overshoot, double margin);
    const Box& box() const { return m_grid.box; }
    /// [lo, hi] per macrocell of the samples added so far (lo > hi: none), before finish: what
    /// builders over parts of the samples merge.
    std::vector<vec2>& rawRanges() { return m_grid.ranges; }
    const glm::uvec3& dims() const { return m_grid.dims; }

private:
    ValueRangeGrid m_grid;
    dvec3 m_cellSize, m_pad;
};

/// Per transfer function: 1 for each transparent macrocell (every preintegration entry between
/// two values of its range is zero, at every level; an empty range counts as [0, 0]).
struct SkipMask {
    Box box;
    glm::uvec3 dims{1u};
    std::vector<uint32_t> transparent;
    double transparentShare = 0.0;  // of the macrocells
};

/// Marks the macrocells whose range the tables map to zero colour and opacity: the table nodes a
/// bilinear lookup of values in [lo, hi] reads are those of cells floor(x(lo)) .. floor(x(hi)) + 1,
/// and every entry between them is zero exactly when the entry of each neighbouring pair of those
/// nodes is (the transfer function's opacity is zero on the whole interval). Microseconds per
/// thousand macrocells: rerun on every transfer-function edit.
SkipMask classifyRanges(const ValueRangeGrid& ranges, const PreintTables& tables);

/// The share of transparent macrocells below which a renderer does not skip: every step pays
/// the check of its macrocell (about 3% of a step on the bucky ball, where 1.4% are
/// transparent), and so few cells cannot give that back.
constexpr double kSkipMinTransparentShare = 0.05;

/// Whether leaping over the mask's transparent macrocells pays for the checks (both renderers).
inline bool skipPays(const SkipMask& mask) {
    return mask.transparentShare >= kSkipMinTransparentShare;
}

/// Where the stretch of transparent macrocells holding eye + t dir ends along the ray: t itself when
/// that macrocell is not transparent, tLimit when the stretch reaches it, else the exit of the last
/// transparent macrocell, crossing at most VMLS_SKIP_MAX_CELLS of them. Mirrors
/// shaders/lib/skip.glsl (in double precision).
double transparentRunEnd(const SkipMask& mask, const dvec3& eye, const dvec3& dir, double t,
                         double tLimit);

/// The adaptive schemes' leap: the start of the first interval from t0 (intervals at
/// t0 + q period) that does not lie wholly inside the transparent stretch at t0; tLimit when the
/// stretch reaches it. Mirrors skipWholeIntervals in shaders/lib/skip.glsl.
double skipWholeIntervals(const SkipMask& mask, const dvec3& eye, const dvec3& dir, double t0,
                          double tLimit, double period);

}  // namespace vmls
