#include "mesh/tet_mesh.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numeric>
#include <random>
#include <thread>

#include "core/error.h"

namespace vmls {

Box boundingBox(const std::vector<dvec3>& points) {
    if (points.empty()) return {};
    Box b{points[0], points[0]};
    for (const dvec3& p : points) {
        b.lo = glm::min(b.lo, p);
        b.hi = glm::max(b.hi, p);
    }
    return b;
}

namespace {

/// A tet's face keyed by its sorted corners, with the tet and the local face (0..3 = the corner
/// it does not contain) packed as tet * 4 + local.
struct FaceRecord {
    uint32_t key[3];
    uint32_t tetFace;
};

bool keyLess(const FaceRecord& x, const FaceRecord& y) {
    if (x.key[0] != y.key[0]) return x.key[0] < y.key[0];
    if (x.key[1] != y.key[1]) return x.key[1] < y.key[1];
    return x.key[2] < y.key[2];
}
bool keyEqual(const FaceRecord& x, const FaceRecord& y) {
    return x.key[0] == y.key[0] && x.key[1] == y.key[1] && x.key[2] == y.key[2];
}

/// Runs body(begin, end) over [0, n) on all cores; the all-pairs neighbour queries of a 1M-point
/// cloud are the only loop here long enough to be worth it.
template <class F>
void parallelFor(size_t n, F body) {
    size_t threads = std::max(1u, std::thread::hardware_concurrency());
    if (n < 10000 || threads == 1) {
        body(size_t(0), n);
        return;
    }
    std::vector<std::thread> pool;
    size_t chunk = (n + threads - 1) / threads;
    for (size_t t = 0; t < threads; ++t) {
        size_t b = t * chunk, e = std::min(n, b + chunk);
        if (b < e) pool.emplace_back(body, b, e);
    }
    for (auto& th : pool) th.join();
}

}  // namespace

std::vector<Tri> boundaryFaces(const TetMesh& mesh) {
    std::vector<FaceRecord> faces;
    faces.reserve(mesh.tets.size() * 4);
    for (size_t t = 0; t < mesh.tets.size(); ++t) {
        for (uint32_t local = 0; local < 4; ++local) {
            FaceRecord r;
            int n = 0;
            for (uint32_t c = 0; c < 4; ++c)
                if (c != local) r.key[n++] = mesh.tets[t][c];
            std::sort(r.key, r.key + 3);
            r.tetFace = uint32_t(t * 4 + local);
            faces.push_back(r);
        }
    }
    std::sort(faces.begin(), faces.end(), keyLess);
    std::vector<Tri> boundary;
    for (size_t i = 0; i < faces.size();) {
        size_t j = i + 1;
        while (j < faces.size() && keyEqual(faces[i], faces[j])) ++j;
        if (j - i > 2) {
            const FaceRecord& r = faces[i];
            fail(mesh.file.string(), ": non-manifold mesh: the face (", r.key[0], ", ", r.key[1],
                 ", ",
                 r.key[2], ") is shared by ", j - i, " tets (tets ", faces[i].tetFace / 4, ", ",
                 faces[i + 1].tetFace / 4, ", ", faces[i + 2].tetFace / 4,
                 "); a face may belong to at most two");
        }
        if (j - i == 1) {
            const Tet& tet = mesh.tets[faces[i].tetFace / 4];
            uint32_t local = faces[i].tetFace % 4;
            Tri f;
            int n = 0;
            for (uint32_t c = 0; c < 4; ++c)
                if (c != local) f[n++] = tet[c];
            // Wind the face so that the opposite corner lies behind it: then its normal points out
            // of this tet, and, as the tet is the only one on the face, out of the mesh. Decided
            // per face, so a mesh of mixed orientation still gets an outward boundary.
            const auto& p = mesh.points;
            if (signedVolume(p[f[0]], p[f[1]], p[f[2]], p[tet[local]]) > 0.0) std::swap(f[1], f[2]);
            boundary.push_back(f);
        }
        i = j;
    }
    return boundary;
}

namespace {
std::vector<uint64_t> sortedEdges(const std::vector<Tri>& faces) {
    std::vector<uint64_t> edges;
    edges.reserve(faces.size() * 3);
    for (const Tri& f : faces)
        for (int e = 0; e < 3; ++e) {
            uint64_t a = f[e], b = f[(e + 1) % 3];
            if (a > b) std::swap(a, b);
            edges.push_back(a << 32 | b);
        }
    std::sort(edges.begin(), edges.end());
    return edges;
}
}  // namespace

OddEdge findOddBoundaryEdge(const std::vector<Tri>& faces) {
    std::vector<uint64_t> edges = sortedEdges(faces);
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if ((j - i) % 2 != 0)
            return {true, uint32_t(edges[i] >> 32), uint32_t(edges[i] & 0xffffffffu), j - i};
        i = j;
    }
    return {};
}

size_t maxFacesPerEdge(const std::vector<Tri>& faces) {
    std::vector<uint64_t> edges = sortedEdges(faces);
    size_t best = 0;
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        best = std::max(best, j - i);
        i = j;
    }
    return best;
}

namespace {

/// The order of `keys` along the Morton curve over their box (21 bits per axis), stable.
std::vector<uint32_t> mortonOrder(const std::vector<dvec3>& keys) {
    const Box box = boundingBox(keys);
    const dvec3 extent = box.hi - box.lo;
    const double scale = std::max(std::max(extent.x, extent.y), extent.z);
    auto spread = [](uint64_t v) {  // 21 bits to every third of 63
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffull;
        v = (v | v << 16) & 0x1f0000ff0000ffull;
        v = (v | v << 8) & 0x100f00f00f00f00full;
        v = (v | v << 4) & 0x10c30c30c30c30c3ull;
        v = (v | v << 2) & 0x1249249249249249ull;
        return v;
    };
    std::vector<uint64_t> codes(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
        const dvec3 u = scale > 0.0 ? (keys[i] - box.lo) / scale : dvec3(0.0);
        const glm::u64vec3 q(glm::clamp(u * 2097151.0, 0.0, 2097151.0));
        codes[i] = spread(q.x) | spread(q.y) << 1 | spread(q.z) << 2;
    }
    std::vector<uint32_t> order(keys.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return codes[a] < codes[b]; });
    return order;
}

}  // namespace

void sortSpatially(TetMesh& mesh, std::vector<std::vector<uint32_t>>* rings) {
    const std::vector<uint32_t> order = mortonOrder(mesh.points);
    std::vector<uint32_t> index(order.size());
    for (uint32_t k = 0; k < order.size(); ++k) index[order[k]] = k;
    std::vector<dvec3> points(order.size());
    std::vector<double> values(order.size());
    for (uint32_t k = 0; k < order.size(); ++k) {
        points[k] = mesh.points[order[k]];
        values[k] = mesh.values[order[k]];
    }
    mesh.points = std::move(points);
    mesh.values = std::move(values);
    if (rings) {
        std::vector<std::vector<uint32_t>> sorted(order.size());
        for (uint32_t k = 0; k < order.size(); ++k) {
            sorted[k] = std::move((*rings)[order[k]]);
            for (uint32_t& v : sorted[k]) v = index[v];
            std::sort(sorted[k].begin(), sorted[k].end());
        }
        *rings = std::move(sorted);
    }
    if (mesh.tets.empty()) return;
    std::vector<dvec3> centroids(mesh.tets.size());
    for (size_t t = 0; t < mesh.tets.size(); ++t) {
        Tet& tet = mesh.tets[t];
        for (uint32_t& v : tet) v = index[v];
        centroids[t] = 0.25 * (mesh.points[tet[0]] + mesh.points[tet[1]] + mesh.points[tet[2]] +
                               mesh.points[tet[3]]);
    }
    const std::vector<uint32_t> tetOrder = mortonOrder(centroids);
    std::vector<Tet> tets(tetOrder.size());
    for (size_t k = 0; k < tetOrder.size(); ++k) tets[k] = mesh.tets[tetOrder[k]];
    mesh.tets = std::move(tets);
}

double medianNearestNeighbourDistance(const std::vector<dvec3>& points) {
    if (points.size() < 2) return 0.0;
    KdTree tree(points);
    std::vector<double> d(points.size());
    parallelFor(points.size(), [&](size_t b, size_t e) {
        for (size_t i = b; i < e; ++i) d[i] = tree.nearestSquared(points[i], 1, uint32_t(i))[0];
    });
    size_t mid = d.size() / 2;
    std::nth_element(d.begin(), d.begin() + long(mid), d.end());
    return std::sqrt(d[mid]);
}

double radiusEdgeRatio(const dvec3& a, const dvec3& b, const dvec3& c, const dvec3& d) {
    dvec3 u = b - a, v = c - a, w = d - a;
    double det = glm::dot(u, glm::cross(v, w));
    double minEdge2 = std::min({glm::dot(u, u), glm::dot(v, v), glm::dot(w, w),
                                glm::dot(c - b, c - b), glm::dot(d - b, d - b),
                                glm::dot(d - c, d - c)});
    if (det == 0.0 || minEdge2 == 0.0) return std::numeric_limits<double>::infinity();
    dvec3 centre = (glm::dot(u, u) * glm::cross(v, w) + glm::dot(v, v) * glm::cross(w, u) +
                    glm::dot(w, w) * glm::cross(u, v)) /
                   (2.0 * det);
    return glm::length(centre) / std::sqrt(minEdge2);
}

namespace {

/// The first pair of identical points (by the larger index) and how many points repeat an
/// earlier one; sorting by coordinates makes this O(n log n) and exact.
struct Duplicates {
    size_t count = 0;
    uint32_t first = 0, second = 0;
};
Duplicates findDuplicates(const std::vector<dvec3>& p) {
    std::vector<uint32_t> order(p.size());
    std::iota(order.begin(), order.end(), 0u);
    auto less = [&](uint32_t a, uint32_t b) {
        if (p[a].x != p[b].x) return p[a].x < p[b].x;
        if (p[a].y != p[b].y) return p[a].y < p[b].y;
        if (p[a].z != p[b].z) return p[a].z < p[b].z;
        return a < b;
    };
    std::sort(order.begin(), order.end(), less);
    Duplicates d;
    size_t groupStart = 0;
    for (size_t i = 1; i < order.size(); ++i) {
        if (p[order[i]] == p[order[groupStart]]) {
            ++d.count;
            if (d.count == 1 || order[i] < d.second) {
                d.first = order[groupStart];  // the smallest index of the group (sorted by index)
                d.second = order[i];
            }
        } else {
            groupStart = i;
        }
    }
    return d;
}

bool finite(const dvec3& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

}  // namespace

std::vector<dvec3> pointsInTets(const TetMesh& mesh, size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<size_t> pick(0, mesh.tets.size() - 1);
    std::exponential_distribution<double> e(1.0);
    std::vector<dvec3> out;
    out.reserve(n);
    for (size_t i = 0; i < n && !mesh.tets.empty(); ++i) {
        const Tet& t = mesh.tets[pick(rng)];
        double w[4], sum = 0.0;
        for (double& x : w) sum += (x = e(rng));
        dvec3 p(0.0);
        for (int k = 0; k < 4; ++k) p += (w[k] / sum) * mesh.points[t[size_t(k)]];
        out.push_back(p);
    }
    return out;
}

std::vector<std::vector<uint32_t>> vertexRings(const TetMesh& mesh) {
    std::vector<std::vector<uint32_t>> rings(mesh.points.size());
    for (const Tet& t : mesh.tets)
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b)
                if (a != b) rings[t[a]].push_back(t[b]);
    for (auto& r : rings) {
        std::sort(r.begin(), r.end());
        r.erase(std::unique(r.begin(), r.end()), r.end());
    }
    return rings;
}

ValidationReport validate(TetMesh& mesh, bool expectCells) {
    const std::string file = mesh.file.string();
    ValidationReport report;
    if (mesh.points.empty()) fail(file, ": the mesh is empty (no points)");
    if (expectCells && mesh.tets.empty())
        fail(file, ": the mesh has no tetrahedra", mesh.skippedCells
                                                       ? cat(" (", mesh.skippedCells,
                                                             " non-tetrahedral cells skipped)")
                                                       : std::string());
    if (mesh.values.size() != mesh.points.size())
        fail(file, ": ", mesh.values.size(), " values for ", mesh.points.size(),
             " points; vmls needs one value per point");
    for (size_t i = 0; i < mesh.points.size(); ++i) {
        const dvec3& p = mesh.points[i];
        if (!finite(p))
            fail(file, ": point ", i, " has a non-finite coordinate (", p.x, ", ", p.y, ", ", p.z,
                 ")");
        if (!std::isfinite(mesh.values[i]))
            fail(file, ": the value of point ", i, " is ", mesh.values[i],
                 "; values must be finite");
    }
    const size_t n = mesh.points.size();
    for (size_t t = 0; t < mesh.tets.size(); ++t)
        for (int c = 0; c < 4; ++c)
            if (mesh.tets[t][c] >= n)
                fail(file, ": tet ", t, " corner ", c, " has point index ", mesh.tets[t][c],
                     ", but there are only ", n, " points (indices 0 .. ", n - 1, ")");

    Duplicates dup = findDuplicates(mesh.points);
    if (dup.count > 0) {
        const dvec3& p = mesh.points[dup.first];
        fail(file, ": ", dup.count, " duplicate point", dup.count > 1 ? "s" : "",
             " (the first: point ",
             dup.second, " repeats point ", dup.first, " at (", p.x, ", ", p.y, ", ", p.z,
             ")); merge them before use");
    }

    if (!mesh.tets.empty()) {
        double meanAbs = 0.0;
        for (const Tet& t : mesh.tets) meanAbs += std::abs(tetVolume(mesh, t));
        meanAbs /= double(mesh.tets.size());
        // Flat relative to the typical tet, so the test does not depend on the units; 1e-10 is
        // far below any sliver a mesher leaves yet above the rounding of coplanar float input.
        const double eps = 1e-10 * meanAbs;
        size_t zero = 0, firstZero = 0;
        for (size_t t = 0; t < mesh.tets.size(); ++t) {
            double v = tetVolume(mesh, mesh.tets[t]);
            if (std::abs(v) <= eps) {
                if (zero++ == 0) firstZero = t;
            } else if (v < 0.0) {
                std::swap(mesh.tets[t][2], mesh.tets[t][3]);
                ++report.inverted;
            }
        }
        if (zero > 0) {
            const Tet& t = mesh.tets[firstZero];
            fail(file, ": ", zero, " zero-volume tet", zero > 1 ? "s" : "",
                 " (|volume| <= 1e-10 x the mean tet volume ", meanAbs, "); the first is tet ",
                 firstZero, " (points ", t[0], ", ", t[1], ", ", t[2], ", ", t[3], ")");
        }
        if (report.inverted > 0)
            std::cerr << "vmls: warning: " << file << ": " << report.inverted << " of "
                      << mesh.tets.size()
                      << " tets were inverted (negative volume); fixed by swapping two vertices\n";
        mesh.invertedFixed = report.inverted;

        std::vector<Tri> faces = boundaryFaces(mesh);
        OddEdge odd = findOddBoundaryEdge(faces);
        if (odd.found)
            fail(file, ": non-manifold boundary: the edge (", odd.a, ", ", odd.b, ") is used by ",
                 odd.faces, " boundary face", odd.faces > 1 ? "s" : "",
                 "; a closed boundary uses each edge an even number of times");
        report.boundaryFaces = faces.size();
    }
    return report;
}

MeshStats computeStats(const TetMesh& mesh) {
    MeshStats s;
    s.points = mesh.points.size();
    s.tets = mesh.tets.size();
    s.box = boundingBox(mesh.points);
    if (!mesh.values.empty()) {
        auto [lo, hi] = std::minmax_element(mesh.values.begin(), mesh.values.end());
        s.minValue = *lo;
        s.maxValue = *hi;
    }
    if (!mesh.tets.empty()) {
        s.minVolume = s.minRadiusEdge = std::numeric_limits<double>::infinity();
        s.maxVolume = s.maxRadiusEdge = -std::numeric_limits<double>::infinity();
        double meanAbs = 0.0;
        for (const Tet& t : mesh.tets) meanAbs += std::abs(tetVolume(mesh, t));
        meanAbs /= double(mesh.tets.size());
        double sumRE = 0.0;
        for (const Tet& t : mesh.tets) {
            const auto& p = mesh.points;
            double v = tetVolume(mesh, t);
            s.minVolume = std::min(s.minVolume, v);
            s.maxVolume = std::max(s.maxVolume, v);
            s.totalVolume += v;
            if (std::abs(v) <= 1e-10 * meanAbs)
                ++s.zeroVolume;
            else if (v < 0.0)
                ++s.negativeVolume;
            double re = radiusEdgeRatio(p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
            s.minRadiusEdge = std::min(s.minRadiusEdge, re);
            s.maxRadiusEdge = std::max(s.maxRadiusEdge, re);
            sumRE += re;
        }
        s.meanVolume = s.totalVolume / double(s.tets);
        s.meanRadiusEdge = sumRE / double(s.tets);
        s.boundaryFaces = boundaryFaces(mesh).size();
    }
    s.medianNN = medianNearestNeighbourDistance(mesh.points);
    return s;
}

}  // namespace vmls
