// Validation and evaluation of the piecewise-linear transfer function (colour and extinction).
#include "preint/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <iterator>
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

std::vector<TransferPoint> mergeIsoPeaks(const std::vector<TransferPoint>& points,
                                         const std::vector<IsoPeak>& isos, dvec2 range) {
    // Constructing the base validates the range and the points (an empty list becomes the ramp).
    const TransferFunction base(
        isos.empty() || !points.empty()
            ? points
            : std::vector<TransferPoint>{TransferPoint{range.x, dvec3(0.0), 0.0},
                                         TransferPoint{range.y, dvec3(0.0), 0.0}},
        range);
    if (isos.empty()) return base.points();

    struct Window {
        IsoPeak peak;
        double lo, hi;  // value - width, value + width
    };
    std::vector<Window> windows;
    for (const IsoPeak& iso : isos) {
        if (!(iso.value >= range.x && iso.value <= range.y))
            fail("[[transfer.iso]] value = ", iso.value, " is outside the transfer range [",
                 range.x, ", ", range.y, "]");
        if (!(iso.width >= 0.0) || !std::isfinite(iso.width))
            fail("[[transfer.iso]] value = ", iso.value, " has width = ", iso.width,
                 "; width must be > 0 (or 0 for 1% of the range)");
        if (!finite(iso.color) || !(iso.tau >= 0.0) || !std::isfinite(iso.tau))
            fail("[[transfer.iso]] value = ", iso.value, " needs a finite colour and a finite "
                 "tau >= 0, got colour (", iso.color.x, ", ", iso.color.y, ", ", iso.color.z,
                 ") and tau = ", iso.tau);
        IsoPeak peak = iso;
        if (peak.width == 0.0) peak.width = 0.01 * (range.y - range.x);
        const Window w{peak, peak.value - peak.width, peak.value + peak.width};
        if (!(w.lo < peak.value && peak.value < w.hi))
            fail("[[transfer.iso]] value = ", iso.value, " has width = ", peak.width,
                 ", too small to tell value - width and value + width from value");
        windows.push_back(w);
    }
    std::sort(windows.begin(), windows.end(),
              [](const Window& a, const Window& b) { return a.peak.value < b.peak.value; });
    for (size_t i = 1; i < windows.size(); ++i) {
        const Window& a = windows[i - 1];
        const Window& b = windows[i];
        // Windows that only touch are fine: they share the edge point.
        if (a.hi > b.lo)
            fail("[[transfer.iso]] peaks at value = ", a.peak.value, " and value = ", b.peak.value,
                 " overlap: their windows [", a.lo, ", ", a.hi, "] and [", b.lo, ", ", b.hi,
                 "] (value - width to value + width) must not overlap; give a smaller width or move them apart");
    }

    auto insideAnyWindow = [&](double s) {
        for (const Window& w : windows)
            if (s > w.lo && s < w.hi) return true;
        return false;
    };
    auto baseHas = [&](double s) {
        for (const TransferPoint& p : base.points())
            if (p.s == s) return true;
        return false;
    };
    std::vector<TransferPoint> added;
    auto addEdge = [&](double s) {
        if (baseHas(s) || (!added.empty() && added.back().s == s)) return;
        const dvec4 v = base.eval(s);
        added.push_back({s, dvec3(v), v.w});
    };
    for (const Window& w : windows) {
        addEdge(w.lo);
        added.push_back({w.peak.value, w.peak.color, w.peak.tau});
        addEdge(w.hi);
    }

    // Merge the kept base points and the peaks' points; both lists are sorted by s, and an equal
    // s (a base step at a window edge) keeps the base points, so the step stays a step.
    std::vector<TransferPoint> kept;
    for (const TransferPoint& p : base.points())
        if (!insideAnyWindow(p.s)) kept.push_back(p);
    std::vector<TransferPoint> result;
    result.reserve(kept.size() + added.size());
    std::merge(kept.begin(), kept.end(), added.begin(), added.end(), std::back_inserter(result),
               [](const TransferPoint& a, const TransferPoint& b) { return a.s < b.s; });
    return result;
}

std::vector<TransferPoint> transferPoints(const TransferParams& params, dvec2 range) {
    if (!params.points.empty()) return params.points;
    return {TransferPoint{range.x, dvec3(1.0), 0.0}, TransferPoint{range.y, dvec3(1.0), 1.0}};
}

}  // namespace vmls
