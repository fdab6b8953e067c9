// Validation and evaluation of the piecewise-linear transfer function (colour and extinction).
#include "preint/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.h"

namespace vmls {

namespace {

bool finite(const dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Points are numbered from 1 in messages, as a user counts the rows of [transfer] points.
void validate(const std::vector<TransferPoint>& points) {
    for (size_t i = 0; i < points.size(); ++i) {
        const TransferPoint& p = points[i];
        size_t n = i + 1;
        if (!std::isfinite(p.s))
            fail("[transfer] points: point ", n, " has s = ", p.s, "; s must be a finite number");
        if (!finite(p.color))
            fail("[transfer] points: point ", n, " has colour (", p.color.x, ", ", p.color.y, ", ",
                 p.color.z, "); r, g, b must be finite numbers");
        if (!std::isfinite(p.tau))
            fail("[transfer] points: point ", n, " has tau = ", p.tau,
                 "; tau must be a finite number");
        if (p.tau < 0.0)
            fail("[transfer] points: point ", n, " has tau = ", p.tau, "; tau must be >= 0");
        if (i == 0) continue;
        const TransferPoint& q = points[i - 1];
        if (p.s < q.s)
            fail("[transfer] points: point ", n, " has s = ", p.s, " below point ", i,
                 "'s s = ", q.s, "; s must ascend");
        // Two equal s make a step; a third would be a point that can never be evaluated.
        if (i >= 2 && p.s == q.s && q.s == points[i - 2].s)
            fail("[transfer] points: points ", i - 1, ", ", i, " and ", n, " all have s = ", p.s,
                 "; equal s is allowed only for a step (two points)");
    }
}

}  // namespace

TransferFunction::TransferFunction(std::vector<TransferPoint> points, dvec2 range)
    : m_points(std::move(points)), m_range(range) {
    if (!std::isfinite(range.x) || !std::isfinite(range.y))
        fail("[transfer] range: (", range.x, ", ", range.y, ") must be finite numbers");
    if (range.x >= range.y)
        fail("[transfer] range: lo = ", range.x, " must be below hi = ", range.y);
    if (m_points.empty()) {
        m_points = {TransferPoint{range.x, dvec3(1.0), 0.0},
                    TransferPoint{range.y, dvec3(1.0), 1.0}};
        return;
    }
    validate(m_points);
}

dvec4 TransferFunction::eval(double s) const {
    // First point strictly above s: at a step (equal s) the value right of the step is taken.
    auto it = std::upper_bound(m_points.begin(), m_points.end(), s,
                               [](double v, const TransferPoint& p) { return v < p.s; });
    if (it == m_points.begin()) return {m_points.front().color, m_points.front().tau};
    if (it == m_points.end()) return {m_points.back().color, m_points.back().tau};
    const TransferPoint& a = *(it - 1);
    const TransferPoint& b = *it;
    double f = (s - a.s) / (b.s - a.s);  // b.s > s >= a.s, so no division by zero
    return dvec4(a.color, a.tau) + f * (dvec4(b.color, b.tau) - dvec4(a.color, a.tau));
}

}  // namespace vmls
