// Piecewise-linear 1D transfer function: colour c(s) and extinction tau(s), linear between control
// points, clamped outside them. The emission term of Eq. 11 is c(s)*tau(s).
#pragma once

#include <vector>

#include "core/math.h"
#include "io/scene.h"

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

}  // namespace vmls
