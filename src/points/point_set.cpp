#include "points/point_set.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <thread>

#include "core/error.h"

namespace vmls {

Box PointSet::box() const {
    Box b{dvec3(std::numeric_limits<double>::max()), dvec3(std::numeric_limits<double>::lowest())};
    for (const dvec3& p : positions) {
        b.lo = glm::min(b.lo, p);
        b.hi = glm::max(b.hi, p);
    }
    return b;
}

KdTree::KdTree(const std::vector<dvec3>& positions) : m_positions(positions) {
    m_order.resize(positions.size());
    std::iota(m_order.begin(), m_order.end(), 0u);
    m_nodes.reserve(2 * positions.size() / 8 + 2);
    if (!positions.empty()) build(0, uint32_t(positions.size()), 0);
}

uint32_t KdTree::build(uint32_t first, uint32_t count, int depth) {
    const uint32_t index = uint32_t(m_nodes.size());
    m_nodes.push_back({0.0, 3, first, count});
    if (count <= 8 || depth > 40) return index;
    // Split the widest axis of the samples' box at the median.
    dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
    for (uint32_t i = first; i < first + count; ++i) {
        lo = glm::min(lo, m_positions[m_order[i]]);
        hi = glm::max(hi, m_positions[m_order[i]]);
    }
    const dvec3 extent = hi - lo;
    const uint32_t axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    const uint32_t half = count / 2;
    auto begin = m_order.begin() + first;
    std::nth_element(begin, begin + half, begin + count, [&](uint32_t a, uint32_t b) {
        return m_positions[a][axis] < m_positions[b][axis];
    });
    const double split = m_positions[m_order[first + half]][axis];
    const uint32_t left = build(first, half, depth + 1);
    const uint32_t right = build(first + half, count - half, depth + 1);
    m_nodes[index] = {split, axis, left, right};
    return index;
}

std::vector<double> KdTree::nearestSquared(const dvec3& x, uint32_t k, uint32_t skip) const {
    std::vector<double> best;  // ascending, at most k
    best.reserve(k + 1);
    auto worst = [&] { return best.size() < k ? std::numeric_limits<double>::max() : best.back(); };
    // Depth-first with the nearer child first; a far child is visited only if the splitting
    // plane is closer than the current k-th distance.
    uint32_t stack[128];
    double planeDist[128];
    int top = 0;
    if (m_nodes.empty()) return best;
    stack[top] = 0;
    planeDist[top++] = 0.0;
    while (top > 0) {
        --top;
        const uint32_t n = stack[top];
        if (planeDist[top] >= worst()) continue;
        const Node& node = m_nodes[n];
        if (node.axis == 3) {
            for (uint32_t i = node.first; i < node.first + node.count; ++i) {
                const uint32_t s = m_order[i];
                if (s == skip) continue;
                const dvec3 d = m_positions[s] - x;
                const double d2 = glm::dot(d, d);
                if (d2 >= worst()) continue;
                best.insert(std::upper_bound(best.begin(), best.end(), d2), d2);
                if (best.size() > k) best.pop_back();
            }
            continue;
        }
        const double delta = x[node.axis] - node.split;
        const uint32_t nearChild = delta < 0.0 ? node.first : node.count;
        const uint32_t farChild = delta < 0.0 ? node.count : node.first;
        if (top + 2 > 128) fail("internal: k-d tree deeper than its query stack");
        stack[top] = farChild;
        planeDist[top++] = delta * delta;
        stack[top] = nearChild;
        planeDist[top++] = 0.0;
    }
    return best;
}

SupportStats assignSupports(PointSet& points, double c, uint32_t k) {
    const size_t n = points.size();
    if (k < 1) fail("neighbours = ", k, " must be >= 1");
    if (!(c > 0.0)) fail("support = ", c, " must be > 0");
    if (n < size_t(k) + 1)
        fail("only ", n, " samples: the support needs at least neighbours + 1 = ", k + 1);
    KdTree tree(points.positions);
    std::vector<double> nearest(n), kth(n);
    // Two threads: each query is independent.
    auto work = [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            std::vector<double> d2 = tree.nearestSquared(points.positions[i], k, uint32_t(i));
            nearest[i] = std::sqrt(d2.front());
            kth[i] = std::sqrt(d2.back());
        }
    };
    std::thread other(work, n / 2, n);
    work(0, n / 2);
    other.join();
    SupportStats stats;
    points.radii.resize(n);
    double sum = 0.0;
    stats.minRadius = std::numeric_limits<double>::max();
    for (size_t i = 0; i < n; ++i) {
        if (!(kth[i] > 0.0))
            fail("sample ", i, " at (", points.positions[i].x, ", ", points.positions[i].y, ", ",
                 points.positions[i].z, ") coincides with its ", k,
                 " nearest neighbours: duplicate points");
        points.radii[i] = c * kth[i];
        sum += points.radii[i];
        stats.minRadius = std::min(stats.minRadius, points.radii[i]);
        stats.maxRadius = std::max(stats.maxRadius, points.radii[i]);
    }
    stats.meanRadius = sum / double(n);
    stats.medianNearest = setMedianNearestUnit(points, std::move(nearest));
    return stats;
}

double setMedianNearestUnit(PointSet& points, std::vector<double> nearest) {
    if (nearest.empty()) {
        KdTree tree(points.positions);
        nearest.resize(points.size());
        for (size_t i = 0; i < points.size(); ++i)
            nearest[i] = std::sqrt(tree.nearestSquared(points.positions[i], 1, uint32_t(i)).front());
    }
    const size_t n = nearest.size();
    std::nth_element(nearest.begin(), nearest.begin() + n / 2, nearest.end());
    if (!(nearest[n / 2] > 0.0))
        fail("the median nearest-neighbour distance is 0: more than half the samples are "
             "duplicates");
    points.unit = nearest[n / 2];
    return points.unit;
}

}  // namespace vmls
