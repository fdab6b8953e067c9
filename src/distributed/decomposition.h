// The split of a volume's domain into axis-aligned bricks, one per rank, balanced by sample count
// (a k-d split), and the bricks' front-to-back order for an eye (one order per view: each split
// plane puts the eye's side first).
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"

namespace vmls {

struct Brick {
    Box own;                          // world; the bricks tile the domain box
    glm::uvec3 cellLo{0}, cellHi{0};  // grids: the cells [lo, hi) the brick owns
};

class Decomposition {
public:
    /// A grid of `dims` samples (dims - 1 cells per axis) at origin + i * spacing in n bricks of
    /// whole cells, each split across the axis with the most cells in proportion to the ranks on
    /// each side. Throws Error when the grid has fewer cells than n bricks need.
    static Decomposition ofGrid(const glm::uvec3& dims, const dvec3& origin, const dvec3& spacing,
                                int n);
    /// Scattered samples in `box` in n bricks, each split across its longest side at the sample
    /// that divides the count in proportion to the ranks on each side. Throws Error when there
    /// are fewer samples than bricks.
    static Decomposition ofPoints(const std::vector<dvec3>& positions, const Box& box, int n);

    const std::vector<Brick>& bricks() const { return m_bricks; }
    /// The bricks front to back as seen from `eye` (anywhere, inside the domain too).
    std::vector<int> visibilityOrder(const dvec3& eye) const;
    /// The split as numbers (its tree and bricks; integers are exact in doubles), for the rank
    /// that computed it to send to the others; fromWords throws Error on a malformed list.
    std::vector<double> toWords() const;
    static Decomposition fromWords(const std::vector<double>& words);

private:
    struct Node {
        int axis = -1;  // -1: a leaf
        double split = 0.0;
        int low = -1, high = -1;  // children (nodes); a leaf: low is the brick
    };
    std::vector<Node> m_nodes;
    std::vector<Brick> m_bricks;
    int addGrid(const glm::uvec3& lo, const glm::uvec3& hi, int n, const dvec3& origin,
                const dvec3& spacing);
    int addPoints(std::vector<uint32_t>& order, size_t first, size_t count, const Box& box, int n,
                  const std::vector<dvec3>& positions);
};

}  // namespace vmls
