// Piecewise-linear 1D transfer function: colour c(s) and extinction tau(s), linear between control
// points, clamped outside them. The emission term of Eq. 11 is c(s)*tau(s).
#pragma once

#include <vector>

#include "base/transfer_params.h"
#include "core/math.h"

namespace vmls {

class TransferFunction {
public:
    /// points: s strictly ascending (equal s allowed only for a step), tau >= 0; range lo < hi.
    /// Empty points: default ramp, colour 1 and tau 0 at lo to colour 1 and tau 1 at hi.
    /// Throws Error on invalid input (message names [transfer] points).
    TransferFunction(std::vector<TransferPoint> points, dvec2 range);

    /// (r, g, b, tau) at scalar s.
    dvec4 eval(double s) const;
    const std::vector<TransferPoint>& points() const { return m_points; }
    dvec2 range() const { return m_range; }

private:
    std::vector<TransferPoint> m_points;
    dvec2 m_range;
};

/// The transfer function's points with each isosurface merged in as a triangular peak: from the
/// base function's value at value - width to (color, tau) at value and back to the base value at
/// value + width; base points strictly inside a peak's window are dropped. width 0 means 1% of
/// range. Throws Error naming [[transfer.iso]] and both values when two peaks overlap, or when a
/// peak's value is outside range.
/// The base function is `points` (validated as TransferFunction does). Empty points with no
/// isos give the default ramp; empty points with isos give a fully transparent base (colour 0,
/// tau 0 everywhere), so a scene with only isosurfaces shows only isosurfaces. Windows that only
/// touch share their edge point, and an edge that falls on a base point reuses it, so the result
/// is sorted, never empty, and a valid TransferFunction over `range`.
/// The transfer function to use over scalar range [range.x, range.y]: params.points, or when empty
/// the default ramp from (colour 1, tau 0) at range.x to (colour 1, tau 1) at range.y.
std::vector<TransferPoint> transferPoints(const TransferParams& params, dvec2 range);

std::vector<TransferPoint> mergeIsoPeaks(const std::vector<TransferPoint>& points,
                                         const std::vector<IsoPeak>& isos, dvec2 range);

}  // namespace vmls
