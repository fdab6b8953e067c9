#include "mesh/curvilinear.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include "core/error.h"

namespace vmls {

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr size_t kFoldedShown = 5;  // folded cells the warning names

// The 5-tet split of a hexahedron, corners numbered di + 2 dj + 4 dk: the central tet of the
// four corners with di + dj + dk even, and the tet cut off at each odd corner. A face then has
// the diagonal between its two even corners; the mirrored split (corner ^ 1, i.e. di flipped)
// uses the odd ones, so alternating the two with the cell parity makes shared faces match.
constexpr uint8_t kSplit[5][4] = {{0, 3, 5, 6}, {1, 0, 3, 5}, {2, 0, 3, 6}, {4, 0, 5, 6},
                                  {7, 3, 5, 6}};

/// The sign of each split's tets in the unit cube (corner c at (c & 1, c >> 1 & 1, c >> 2)), by
/// mirror f: the tets' vertex orders are not all of one orientation, and the mirror flips them.
/// A cell of a right-handed grid gives each tet this sign, a left-handed one the opposite.
std::array<std::array<double, 5>, 2> splitSigns() {
    std::array<std::array<double, 5>, 2> sign{};
    for (uint32_t f = 0; f < 2; ++f)
        for (int s = 0; s < 5; ++s) {
            dvec3 x[4];
            for (int m = 0; m < 4; ++m) {
                const uint32_t c = kSplit[s][m] ^ f;
                x[m] = dvec3(c & 1, (c >> 1) & 1, c >> 2);
            }
            sign[f][size_t(s)] = signedVolume(x[0], x[1], x[2], x[3]) > 0.0 ? 1.0 : -1.0;
        }
    return sign;
}

/// A cell with all 8 corners used: where it is and its corners' vertices.
struct Cell {
    uint32_t block, i, j, k;
    std::array<uint32_t, 8> vertex;
};

}  // namespace

CurvilinearMesh tetrahedralize(const CurvilinearGrid& grid) {
    std::vector<const CurvilinearGrid*> blocks{&grid};
    for (const CurvilinearGrid& b : grid.moreBlocks) blocks.push_back(&b);
    const bool several = blocks.size() > 1;
    auto blockName = [&](size_t b) {
        return several ? cat("block ", blocks[b]->block, " ") : std::string();
    };
    std::vector<size_t> offset(blocks.size() + 1, 0);  // first grid index of each block
    for (size_t b = 0; b < blocks.size(); ++b) {
        const CurvilinearGrid& g = *blocks[b];
        const uvec3 n = g.dims;
        const size_t count = size_t(n.x) * n.y * n.z;
        if (g.points.size() != count || g.values.size() != count ||
            (!g.blank.empty() && g.blank.size() != count))
            fail(grid.file.string(), ": ", blockName(b), "grid of ", n.x, "x", n.y, "x", n.z,
                 " with ", g.points.size(), " points, ", g.values.size(), " values and ",
                 g.blank.size(), " IBLANK entries");
        offset[b + 1] = offset[b] + count;
    }
    const size_t count = offset.back();
    if (count >= kNone)
        fail(grid.file.string(), ": ", count, " grid points are more than a mesh can index");

    CurvilinearMesh out;
    TetMesh& mesh = out.mesh;
    mesh.file = grid.file;
    mesh.format = grid.format;
    mesh.valueName = grid.valueName;

    // Every block's points in one grid index.
    std::vector<dvec3> p(count);
    std::vector<double> value(count);
    std::vector<char> used(count);
    for (size_t b = 0; b < blocks.size(); ++b)
        for (size_t l = 0; l < blocks[b]->points.size(); ++l) {
            p[offset[b] + l] = blocks[b]->points[l];
            value[offset[b] + l] = blocks[b]->values[l];
            used[offset[b] + l] = blocks[b]->used(l);
        }
    auto blockOf = [&](size_t g) {
        return size_t(std::upper_bound(offset.begin(), offset.end(), g) - offset.begin()) - 1;
    };
    // Parity of i + j + k of grid point g in its block b.
    auto parity = [&](size_t g, size_t b) {
        const uvec3 n = blocks[b]->dims;
        const size_t l = g - offset[b];
        return uint32_t((l % n.x + l / n.x % n.y + l / (size_t(n.x) * n.y)) & 1);
    };

    // Weld exactly equal points: sorted by coordinates (then index), each run of equal points
    // maps to its first, smallest index; vertices are numbered in grid order of those.
    std::vector<uint32_t> order;
    for (size_t g = 0; g < count; ++g)
        if (used[g]) order.push_back(uint32_t(g));
    out.blankedPoints = count - order.size();
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        if (p[a].x != p[b].x) return p[a].x < p[b].x;
        if (p[a].y != p[b].y) return p[a].y < p[b].y;
        if (p[a].z != p[b].z) return p[a].z < p[b].z;
        return a < b;
    });
    std::vector<uint32_t> first(count, kNone);
    for (size_t r = 0, s = 0; r < order.size(); ++r) {
        if (p[order[r]] != p[order[s]]) s = r;
        first[order[r]] = order[s];
    }
    out.vertexOf.assign(count, kNone);
    std::vector<uint32_t> merged;  // grid points per vertex
    for (size_t g = 0; g < count; ++g) {
        if (first[g] == kNone) continue;
        if (first[g] == g) {
            out.vertexOf[g] = uint32_t(mesh.points.size());
            mesh.points.push_back(p[g]);
            mesh.values.push_back(0.0);
            merged.push_back(0);
        } else {
            out.vertexOf[g] = out.vertexOf[first[g]];
            ++out.weldedPoints;
        }
        mesh.values[out.vertexOf[g]] += value[g];
        ++merged[out.vertexOf[g]];
    }
    for (size_t v = 0; v < mesh.values.size(); ++v) mesh.values[v] /= merged[v];

    // Face diagonals run between points of even i + j + k (+ the block's flip). Two blocks welded
    // at an interface conform when their welded points agree on that parity, so each block's
    // flip follows from the first block it touches, by the parity most of their welded points
    // ask for (a point also welded within its block, on a collapsed edge, may ask otherwise). A
    // block that touches others both ways keeps the first, and that interface is split both ways
    // (still closed, not conforming).
    std::vector<uint32_t> flip(blocks.size(), 0);
    if (several) {
        std::map<std::pair<size_t, size_t>, std::array<size_t, 2>> votes;
        for (size_t g = 0; g < count; ++g) {
            if (first[g] == kNone || first[g] == g) continue;
            const size_t a = blockOf(first[g]), b = blockOf(g);
            if (a == b) continue;
            ++votes[{std::min(a, b), std::max(a, b)}][parity(first[g], a) ^ parity(g, b)];
        }
        std::vector<std::vector<std::pair<size_t, uint32_t>>> links(blocks.size());
        for (const auto& [pair, n] : votes) {
            const uint32_t rel = n[1] > n[0] ? 1 : 0;
            links[pair.first].emplace_back(pair.second, rel);
            links[pair.second].emplace_back(pair.first, rel);
        }
        std::vector<char> seen(blocks.size(), 0);
        for (size_t root = 0; root < blocks.size(); ++root) {
            if (seen[root]) continue;
            seen[root] = 1;
            std::vector<size_t> stack{root};
            while (!stack.empty()) {
                const size_t a = stack.back();
                stack.pop_back();
                for (auto [b, rel] : links[a])
                    if (!seen[b]) {
                        seen[b] = 1;
                        flip[b] = flip[a] ^ rel;
                        stack.push_back(b);
                    }
            }
        }
    }

    // Every fully used cell; in several blocks, a cell whose 8 vertices an earlier block's cell
    // has is the same cell twice (blocks overlapping by a layer of shared points).
    std::vector<Cell> cells;
    for (size_t b = 0; b < blocks.size(); ++b) {
        const CurvilinearGrid& g = *blocks[b];
        const uvec3 n = g.dims;
        for (uint32_t k = 0; k + 1 < n.z; ++k)
            for (uint32_t j = 0; j + 1 < n.y; ++j)
                for (uint32_t i = 0; i + 1 < n.x; ++i) {
                    Cell c{uint32_t(b), i, j, k, {}};
                    bool all = true;
                    for (uint32_t m = 0; m < 8 && all; ++m) {
                        const size_t at =
                            offset[b] + g.index(i + (m & 1), j + ((m >> 1) & 1), k + (m >> 2));
                        all = used[at] != 0;
                        c.vertex[m] = out.vertexOf[at];
                    }
                    if (all) cells.push_back(c);
                }
    }
    out.cells = cells.size();
    std::vector<char> skip(cells.size(), 0);
    if (several) {
        std::vector<std::pair<std::array<uint32_t, 8>, size_t>> keys(cells.size());
        for (size_t c = 0; c < cells.size(); ++c) {
            keys[c] = {cells[c].vertex, c};
            std::sort(keys[c].first.begin(), keys[c].first.end());
        }
        std::sort(keys.begin(), keys.end());
        for (size_t r = 1; r < keys.size(); ++r)
            if (keys[r].first == keys[r - 1].first &&
                cells[keys[r].second].block != cells[keys[r - 1].second].block) {
                skip[keys[r].second] = 1;
                ++out.duplicateCells;
            }
    }

    // Tets of the cells with their signed volumes; a tet with a repeated (welded) vertex has no
    // volume. Volumes are signed as in a right-handed grid (positive there).
    const auto reference = splitSigns();
    std::vector<Tet> tets;
    std::vector<double> volume;
    std::vector<uint32_t> cellOf;
    for (size_t c = 0; c < cells.size(); ++c) {
        if (skip[c]) continue;
        const Cell& cell = cells[c];
        const uint32_t f = (cell.i + cell.j + cell.k + flip[cell.block]) & 1;
        for (int s = 0; s < 5; ++s) {
            Tet t;
            for (int m = 0; m < 4; ++m) t[m] = cell.vertex[kSplit[s][m] ^ f];
            if (reference[f][size_t(s)] < 0.0) std::swap(t[2], t[3]);
            const bool repeated = t[0] == t[1] || t[0] == t[2] || t[0] == t[3] || t[1] == t[2] ||
                                  t[1] == t[3] || t[2] == t[3];
            if (repeated) {
                ++out.droppedTets;
                continue;
            }
            tets.push_back(t);
            volume.push_back(tetVolume(mesh, t));
            cellOf.push_back(uint32_t(c));
        }
    }

    // Each block's handedness is the sign most of its (not flat) tets have; a cell with a tet of
    // the other sign is folded or inverted. Its tets would overlap their neighbours' with the
    // orientation flipped, so the cell is left out: a small hole in the domain, whose boundary
    // (its neighbours' faces) stays consistently oriented. Its points stay samples.
    double meanAbs = 0.0;
    for (double v : volume) meanAbs += std::abs(v);
    meanAbs /= double(std::max<size_t>(volume.size(), 1));
    const double eps0 = 1e-10 * meanAbs;
    std::vector<size_t> positive(blocks.size(), 0), negative(blocks.size(), 0);
    for (size_t t = 0; t < tets.size(); ++t) {
        const uint32_t b = cells[cellOf[t]].block;
        positive[b] += volume[t] > eps0 ? 1 : 0;
        negative[b] += volume[t] < -eps0 ? 1 : 0;
    }
    std::vector<double> sign(blocks.size());
    for (size_t b = 0; b < blocks.size(); ++b) sign[b] = positive[b] >= negative[b] ? 1.0 : -1.0;
    std::vector<char> folded(cells.size(), 0);
    for (size_t t = 0; t < tets.size(); ++t)
        if (sign[cells[cellOf[t]].block] * volume[t] < -eps0 && !folded[cellOf[t]]) {
            folded[cellOf[t]] = 1;
            ++out.foldedCells;
        }
    for (size_t c = 0, shown = 0; c < cells.size() && shown < kFoldedShown; ++c)
        if (folded[c]) {
            const Cell& cell = cells[c];
            out.foldedWhere += cat(shown++ ? ", " : "", "block ", blocks[cell.block]->block,
                                   " (i, j, k) = (", cell.i, ", ", cell.j, ", ", cell.k, ")");
        }
    if (out.foldedCells > 0 && 2 * out.foldedCells > out.cells)
        fail(grid.file.string(), ": ", out.foldedCells, " of ", out.cells,
             " cells are folded or inverted (tets of both orientations in each; the first: ",
             out.foldedWhere, "); that is most of the grid, which is no usable grid (wrong "
             "dimensions or point order?)");
    if (out.foldedCells > 0)
        std::cerr << "vmls: warning: " << grid.file.string() << ": " << out.foldedCells << " of "
                  << out.cells
                  << " cells are folded or inverted (a tet of theirs is oriented against the rest "
                     "of the block) and left out of the tets; their points stay samples. "
                  << (out.foldedCells > kFoldedShown ? "The first: " : "They are: ")
                  << out.foldedWhere << "\n";

    // Orient every kept tet positively (a left-handed block gives negative ones), then drop the
    // flat ones with validate()'s test; dropping raises the mean, so repeat until none is left.
    size_t kept = 0;
    for (size_t t = 0; t < tets.size(); ++t) {
        if (folded[cellOf[t]]) continue;
        Tet tet = tets[t];
        const double s = sign[cells[cellOf[t]].block];
        if (s < 0.0) std::swap(tet[2], tet[3]);
        tets[kept] = tet;
        volume[kept++] = s * volume[t];
    }
    tets.resize(kept);
    volume.resize(kept);
    for (size_t flat = 1; flat > 0 && !tets.empty();) {
        const double eps =
            1e-10 * std::accumulate(volume.begin(), volume.end(), 0.0) / double(tets.size());
        kept = 0;
        for (size_t t = 0; t < tets.size(); ++t)
            if (volume[t] > eps) {
                tets[kept] = tets[t];
                volume[kept++] = volume[t];
            }
        flat = tets.size() - kept;
        out.droppedTets += flat;
        tets.resize(kept);
        volume.resize(kept);
    }
    mesh.tets = std::move(tets);
    validate(mesh, true);

    // One-rings along the grid lines, merged over the grid points of each welded vertex.
    out.rings.assign(mesh.points.size(), {});
    for (size_t b = 0; b < blocks.size(); ++b) {
        const uvec3 n = blocks[b]->dims;
        const size_t stride[3] = {1, n.x, size_t(n.x) * n.y};
        for (size_t l = 0; l < blocks[b]->points.size(); ++l) {
            const size_t g = offset[b] + l;
            const uint32_t v = out.vertexOf[g];
            if (v == kNone) continue;
            const uint32_t c[3] = {uint32_t(l % n.x), uint32_t(l / n.x % n.y),
                                   uint32_t(l / (size_t(n.x) * n.y))};
            auto add = [&](size_t h) {
                if (out.vertexOf[h] != kNone && out.vertexOf[h] != v)
                    out.rings[v].push_back(out.vertexOf[h]);
            };
            for (int a = 0; a < 3; ++a) {
                if (c[a] > 0) add(g - stride[a]);
                if (c[a] + 1 < n[a]) add(g + stride[a]);
            }
        }
    }
    for (auto& ring : out.rings) {
        std::sort(ring.begin(), ring.end());
        ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    }
    return out;
}

}  // namespace vmls
