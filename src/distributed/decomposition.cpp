// k-d split of a grid's cells or of scattered samples into bricks, and their visibility order.
#include "distributed/decomposition.h"

#include <algorithm>
#include <numeric>

#include "core/error.h"

namespace vmls {

Decomposition Decomposition::ofGrid(const glm::uvec3& dims, const dvec3& origin,
                                    const dvec3& spacing, int n) {
    if (n < 1) fail("internal: a decomposition into ", n, " bricks");
    const glm::uvec3 cells = glm::max(dims, glm::uvec3(1u)) - glm::uvec3(1u);
    const uint64_t total = uint64_t(cells.x) * cells.y * cells.z;
    if (total < uint64_t(n))
        fail("the grid has ", total, " cells, fewer than the ", n, " bricks of ", n,
             " ranks; use at most ", total, " ranks");
    Decomposition d;
    d.addGrid(glm::uvec3(0u), cells, n, origin, spacing);
    return d;
}

int Decomposition::addGrid(const glm::uvec3& lo, const glm::uvec3& hi, int n, const dvec3& origin,
                           const dvec3& spacing) {
    const int id = int(m_nodes.size());
    m_nodes.emplace_back();
    if (n == 1) {
        Brick b;
        b.cellLo = lo;
        b.cellHi = hi;
        b.own = {origin + dvec3(lo) * spacing, origin + dvec3(hi) * spacing};
        m_nodes[size_t(id)].low = int(m_bricks.size());
        m_bricks.push_back(b);
        return id;
    }
    // The axis with the most cells that can hold both sides' bricks.
    const glm::uvec3 extent = hi - lo;
    const int nLow = n / 2;
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (extent[a] > extent[axis]) axis = a;
    // The cut in proportion to the ranks on each side; each side keeps a cell per brick.
    const uint64_t slab = uint64_t(extent.x) * extent.y * extent.z / std::max(extent[axis], 1u);
    const uint64_t share = (uint64_t(extent[axis]) * uint64_t(nLow) + uint64_t(n) / 2) / uint64_t(n);
    const uint32_t cut =
        lo[axis] + uint32_t(std::clamp<uint64_t>(share, 1, std::max(extent[axis], 2u) - 1));
    if (extent[axis] < 2 || uint64_t(cut - lo[axis]) * slab < uint64_t(nLow) ||
        uint64_t(hi[axis] - cut) * slab < uint64_t(n - nLow))
        fail("the grid's cells cannot be split into ", n, " bricks of whole cells; use fewer ranks");
    glm::uvec3 midHi = hi, midLo = lo;
    midHi[axis] = cut;
    midLo[axis] = cut;
    const int low = addGrid(lo, midHi, nLow, origin, spacing);
    const int high = addGrid(midLo, hi, n - nLow, origin, spacing);
    Node& node = m_nodes[size_t(id)];
    node.axis = axis;
    node.split = origin[axis] + double(cut) * spacing[axis];
    node.low = low;
    node.high = high;
    return id;
}

Decomposition Decomposition::ofPoints(const std::vector<dvec3>& positions, const Box& box, int n) {
    if (n < 1) fail("internal: a decomposition into ", n, " bricks");
    if (positions.size() < size_t(n))
        fail("the data has ", positions.size(), " samples, fewer than the ", n, " bricks of ", n,
             " ranks; use at most ", positions.size(), " ranks");
    std::vector<uint32_t> order(positions.size());
    std::iota(order.begin(), order.end(), 0u);
    Decomposition d;
    d.addPoints(order, 0, order.size(), box, n, positions);
    return d;
}

int Decomposition::addPoints(std::vector<uint32_t>& order, size_t first, size_t count,
                             const Box& box, int n, const std::vector<dvec3>& positions) {
    const int id = int(m_nodes.size());
    m_nodes.emplace_back();
    if (n == 1) {
        m_nodes[size_t(id)].low = int(m_bricks.size());
        m_bricks.push_back(Brick{box, {}, {}});
        return id;
    }
    const dvec3 size = box.hi - box.lo;
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (size[a] > size[axis]) axis = a;
    const int nLow = n / 2;
    const size_t k = std::max<size_t>(1, (count * size_t(nLow) + size_t(n) / 2) / size_t(n));
    auto begin = order.begin() + std::ptrdiff_t(first);
    auto less = [&](uint32_t a, uint32_t b) { return positions[a][axis] < positions[b][axis]; };
    std::nth_element(begin, begin + std::ptrdiff_t(k), begin + std::ptrdiff_t(count), less);
    const double above = positions[*(begin + std::ptrdiff_t(k))][axis];
    const double below = positions[*std::max_element(begin, begin + std::ptrdiff_t(k), less)][axis];
    // The plane halfway between the two samples at the cut (a sample on it counts as above).
    const double split = std::clamp(0.5 * (below + above), box.lo[axis], box.hi[axis]);
    Box lowBox = box, highBox = box;
    lowBox.hi[axis] = split;
    highBox.lo[axis] = split;
    const int low = addPoints(order, first, k, lowBox, nLow, positions);
    const int high = addPoints(order, first + k, count - k, highBox, n - nLow, positions);
    Node& node = m_nodes[size_t(id)];
    node.axis = axis;
    node.split = split;
    node.low = low;
    node.high = high;
    return id;
}

std::vector<int> Decomposition::visibilityOrder(const dvec3& eye) const {
    std::vector<int> order;
    std::vector<int> stack{0};
    while (!stack.empty()) {
        const Node& node = m_nodes[size_t(stack.back())];
        stack.pop_back();
        if (node.axis < 0) {
            order.push_back(node.low);
            continue;
        }
        // Near side first: pushed last.
        const bool lowFirst = eye[node.axis] < node.split;
        stack.push_back(lowFirst ? node.high : node.low);
        stack.push_back(lowFirst ? node.low : node.high);
    }
    return order;
}

std::vector<double> Decomposition::toWords() const {
    std::vector<double> w{double(m_nodes.size()), double(m_bricks.size())};
    for (const Node& n : m_nodes) w.insert(w.end(), {double(n.axis), n.split, double(n.low), double(n.high)});
    for (const Brick& b : m_bricks)
        for (int a = 0; a < 3; ++a)
            w.insert(w.end(), {b.own.lo[a], b.own.hi[a], double(b.cellLo[a]), double(b.cellHi[a])});
    return w;
}

Decomposition Decomposition::fromWords(const std::vector<double>& w) {
    if (w.size() < 2 || w.size() != 2 + size_t(w[0]) * 4 + size_t(w[1]) * 12)
        fail("internal: a decomposition of ", w.size(), " words does not hold its tree");
    Decomposition d;
    d.m_nodes.resize(size_t(w[0]));
    d.m_bricks.resize(size_t(w[1]));
    size_t at = 2;
    for (Node& n : d.m_nodes) {
        n.axis = int(w[at]);
        n.split = w[at + 1];
        n.low = int(w[at + 2]);
        n.high = int(w[at + 3]);
        at += 4;
    }
    for (Brick& b : d.m_bricks)
        for (int a = 0; a < 3; ++a, at += 4) {
            b.own.lo[a] = w[at];
            b.own.hi[a] = w[at + 1];
            b.cellLo[a] = uint32_t(w[at + 2]);
            b.cellHi[a] = uint32_t(w[at + 3]);
        }
    return d;
}

}  // namespace vmls
