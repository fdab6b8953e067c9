// Edits keep the transfer function valid for TransferFunction: s ascending within the range,
// tau >= 0, at least two points.
#include "view/transfer_editor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "preint/transfer_function.h"

namespace vmls {

TransferEditor::TransferEditor(const TransferParams& desc, dvec2 range) : m_desc(desc), m_range(range) {
    if (!(range.y > range.x)) fail("the transfer function's range is empty (", range.x, " .. ", range.y, ")");
    m_desc.points = transferPoints(desc, range);
    if (m_desc.points.size() < 2) {
        // A single point: a constant function made of two.
        TransferPoint p = m_desc.points.empty() ? TransferPoint{} : m_desc.points[0];
        m_desc.points = {p, p};
        m_desc.points[0].s = range.x;
        m_desc.points[1].s = range.y;
    }
}

void TransferEditor::movePoint(size_t i, double s, double tau) {
    std::vector<TransferPoint>& pts = m_desc.points;
    TransferPoint& p = pts.at(i);
    // Neighbours bound s with a gap of 1e-6 of the range, so no two points (and no step) merge.
    const double gap = 1e-6 * (m_range.y - m_range.x);
    double lo = i > 0 ? pts[i - 1].s + gap : std::min(m_range.x, p.s);
    double hi = i + 1 < pts.size() ? pts[i + 1].s - gap : std::max(m_range.y, p.s);
    if (std::isfinite(s) && lo <= hi) p.s = std::clamp(s, lo, hi);
    if (std::isfinite(tau)) p.tau = std::max(0.0, tau);
}

size_t TransferEditor::addPoint(double s) {
    s = std::clamp(std::isfinite(s) ? s : m_range.x, m_range.x, m_range.y);
    std::vector<TransferPoint>& pts = m_desc.points;
    dvec4 v = TransferFunction(pts, m_range).eval(s);
    TransferPoint p{s, dvec3(v), v.w};
    auto at = std::upper_bound(pts.begin(), pts.end(), s,
                               [](double x, const TransferPoint& q) { return x < q.s; });
    // Not onto an existing point: a third point at the same s would be invalid.
    const double gap = 1e-6 * (m_range.y - m_range.x);
    if ((at != pts.begin() && s - std::prev(at)->s < gap) || (at != pts.end() && at->s - s < gap))
        return size_t(std::distance(pts.begin(), at == pts.begin() ? at : std::prev(at)));
    return size_t(std::distance(pts.begin(), pts.insert(at, p)));
}

bool TransferEditor::removePoint(size_t i) {
    if (m_desc.points.size() <= 2 || i >= m_desc.points.size()) return false;
    m_desc.points.erase(m_desc.points.begin() + ptrdiff_t(i));
    return true;
}

void TransferEditor::setColor(size_t i, const dvec3& color) {
    m_desc.points.at(i).color = glm::clamp(color, dvec3(0.0), dvec3(1e6));
}

size_t TransferEditor::addIso(double value, const dvec3& color, double tau) {
    IsoPeak iso;
    iso.value = std::clamp(value, m_range.x, m_range.y);
    iso.color = color;
    iso.tau = std::max(0.0, tau);
    iso.width = 0.01 * (m_range.y - m_range.x);
    m_desc.isos.push_back(iso);
    return m_desc.isos.size() - 1;
}

void TransferEditor::setIso(size_t i, const IsoPeak& iso) {
    IsoPeak& p = m_desc.isos.at(i);
    p = iso;
    p.value = std::clamp(iso.value, m_range.x, m_range.y);
    p.tau = std::max(0.0, iso.tau);
    p.width = std::max(iso.width, 1e-6 * (m_range.y - m_range.x));
}

void TransferEditor::removeIso(size_t i) {
    if (i < m_desc.isos.size()) m_desc.isos.erase(m_desc.isos.begin() + ptrdiff_t(i));
}

std::optional<size_t> TransferEditor::pick(double s, double tau, double tauScale, double radius) const {
    std::optional<size_t> best;
    double bestD = radius;
    const double w = m_range.y - m_range.x;
    for (size_t i = 0; i < m_desc.points.size(); ++i) {
        const TransferPoint& p = m_desc.points[i];
        double d = std::hypot((p.s - s) / w, (p.tau - tau) / tauScale);
        if (d <= bestD) {
            bestD = d;
            best = i;
        }
    }
    return best;
}

}  // namespace vmls
