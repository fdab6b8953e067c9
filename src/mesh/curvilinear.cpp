#include "mesh/curvilinear.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"

namespace vmls {

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

// The 5-tet split of a hexahedron, corners numbered di + 2 dj + 4 dk: the central tet of the
// four corners with di + dj + dk even, and the tet cut off at each odd corner. A face then has
// the diagonal between its two even corners; the mirrored split (corner ^ 1, i.e. di flipped)
// uses the odd ones, so alternating the two with the cell parity makes shared faces match.
constexpr uint8_t kSplit[5][4] = {{0, 3, 5, 6}, {1, 0, 3, 5}, {2, 0, 3, 6}, {4, 0, 5, 6},
                                  {7, 3, 5, 6}};

}  // namespace

CurvilinearMesh tetrahedralize(const CurvilinearGrid& grid) {
    const uvec3 n = grid.dims;
    const size_t count = size_t(n.x) * n.y * n.z;
    if (grid.points.size() != count || grid.values.size() != count ||
        (!grid.blank.empty() && grid.blank.size() != count))
        fail(grid.file.string(), ": grid of ", n.x, "x", n.y, "x", n.z, " with ",
             grid.points.size(), " points, ", grid.values.size(), " values and ",
             grid.blank.size(), " IBLANK entries");

    CurvilinearMesh out;
    TetMesh& mesh = out.mesh;
    mesh.file = grid.file;
    mesh.format = grid.format;
    mesh.valueName = grid.valueName;

    // Weld exactly equal points: sorted by coordinates (then index), each run of equal points
    // maps to its first, smallest index; vertices are numbered in grid order of those.
    std::vector<uint32_t> order;
    for (size_t g = 0; g < count; ++g)
        if (grid.used(g)) order.push_back(uint32_t(g));
    out.blankedPoints = count - order.size();
    const auto& p = grid.points;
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
        mesh.values[out.vertexOf[g]] += grid.values[g];
        ++merged[out.vertexOf[g]];
    }
    for (size_t v = 0; v < mesh.values.size(); ++v) mesh.values[v] /= merged[v];

    // Tets of every fully used cell; a tet with a repeated (welded) vertex has no volume.
    std::vector<Tet> tets;
    for (uint32_t k = 0; k + 1 < n.z; ++k)
        for (uint32_t j = 0; j + 1 < n.y; ++j)
            for (uint32_t i = 0; i + 1 < n.x; ++i) {
                size_t corner[8];
                bool used = true;
                for (uint32_t c = 0; c < 8; ++c) {
                    corner[c] = grid.index(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
                    used = used && grid.used(corner[c]);
                }
                if (!used) continue;
                ++out.cells;
                const uint32_t flip = (i + j + k) & 1;
                for (const auto& split : kSplit) {
                    Tet t;
                    for (int m = 0; m < 4; ++m) t[m] = out.vertexOf[corner[split[m] ^ flip]];
                    bool repeated = t[0] == t[1] || t[0] == t[2] || t[0] == t[3] ||
                                    t[1] == t[2] || t[1] == t[3] || t[2] == t[3];
                    if (repeated)
                        ++out.droppedTets;
                    else
                        tets.push_back(t);
                }
            }

    // Orient every tet positively (a left-handed grid gives negative ones), then drop the flat
    // ones with validate()'s test; dropping raises the mean, so repeat until none is left.
    std::vector<double> volume(tets.size());
    for (size_t t = 0; t < tets.size(); ++t) {
        volume[t] = tetVolume(mesh, tets[t]);
        if (volume[t] < 0.0) {
            std::swap(tets[t][2], tets[t][3]);
            volume[t] = -volume[t];
        }
    }
    for (size_t flat = 1; flat > 0 && !tets.empty();) {
        const double eps =
            1e-10 * std::accumulate(volume.begin(), volume.end(), 0.0) / double(tets.size());
        size_t kept = 0;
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
    for (size_t g = 0; g < count; ++g) {
        const uint32_t v = out.vertexOf[g];
        if (v == kNone) continue;
        const uint32_t c[3] = {uint32_t(g % n.x), uint32_t(g / n.x % n.y),
                               uint32_t(g / (size_t(n.x) * n.y))};
        const size_t stride[3] = {1, n.x, size_t(n.x) * n.y};
        auto add = [&](size_t h) {
            if (out.vertexOf[h] != kNone && out.vertexOf[h] != v)
                out.rings[v].push_back(out.vertexOf[h]);
        };
        for (int a = 0; a < 3; ++a) {
            if (c[a] > 0) add(g - stride[a]);
            if (c[a] + 1 < n[a]) add(g + stride[a]);
        }
    }
    for (auto& ring : out.rings) {
        std::sort(ring.begin(), ring.end());
        ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    }
    return out;
}

}  // namespace vmls
