// Validation, SAH BVH, GPU flattening and the double-precision watertight reference.
#include "hull/hull.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/progress.h"
#include "shared/hull_layout.h"

namespace vmls {
namespace {

constexpr uint32_t kLeafSize = VMLS_HULL_LEAF_SIZE;
static_assert(kLeafSize < (1u << VMLS_HULL_COUNT_BITS), "a leaf's count must fit its bits of the node texel");
constexpr uint32_t kMaxDepth = kHullMaxDepth;
constexpr int kBins = 16;

Box emptyBox() {
    constexpr double inf = std::numeric_limits<double>::infinity();
    return {dvec3(inf), dvec3(-inf)};
}
void grow(Box& b, const dvec3& p) {
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
}
void grow(Box& b, const Box& o) {
    b.lo = glm::min(b.lo, o.lo);
    b.hi = glm::max(b.hi, o.hi);
}
double halfArea(const Box& b) {
    dvec3 e = glm::max(b.hi - b.lo, dvec3(0.0));
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

// Levels a subtree of n triangles needs below its root when split evenly.
uint32_t levelsNeeded(size_t n) {
    uint32_t levels = 0;
    for (size_t leaves = (n + kLeafSize - 1) / kLeafSize; leaves > 1; leaves = (leaves + 1) / 2)
        ++levels;
    return levels;
}

struct Builder {
    const HullSurface& s;
    std::vector<Box> triBoxes;
    std::vector<dvec3> centroids;
    std::vector<uint32_t>& order;
    std::vector<BvhNode>& nodes;
    double pad;
    uint32_t maxDepth = 0, leaves = 0;

    uint32_t build(uint32_t begin, uint32_t end, uint32_t depth) {
        uint32_t index = uint32_t(nodes.size());
        nodes.emplace_back();
        Box box = emptyBox(), cbox = emptyBox();
        for (uint32_t i = begin; i < end; ++i) {
            grow(box, triBoxes[order[i]]);
            grow(cbox, centroids[order[i]]);
        }
        // Padding makes the float box tests on the GPU (and these in double) conservative: a ray
        // that touches a triangle is strictly inside every box on the way to its leaf.
        nodes[index].box = {box.lo - pad, box.hi + pad};
        maxDepth = std::max(maxDepth, depth);
        const uint32_t n = end - begin;
        if (n <= kLeafSize) {
            nodes[index].index = begin;
            nodes[index].count = n;
            ++leaves;
            return index;
        }
        uint32_t mid = sahSplit(begin, end, cbox);
        // Keep the depth bounded: fall back to an even split when the SAH's larger child could
        // not be finished in the levels left.
        uint32_t left = depth + 1 >= kMaxDepth ? 0 : kMaxDepth - depth - 1;
        if (mid == begin || mid == end ||
            levelsNeeded(std::max(mid - begin, end - mid)) > left) {
            dvec3 e = cbox.hi - cbox.lo;
            int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
            mid = begin + n / 2;
            std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                             [&](uint32_t a, uint32_t b) {
                                 return centroids[a][axis] < centroids[b][axis];
                             });
        }
        build(begin, mid, depth + 1);  // lands at index + 1
        uint32_t right = build(mid, end, depth + 1);
        nodes[index].index = right;
        nodes[index].count = 0;
        return index;
    }

    // Binned SAH on the centroid box's longest axis; returns the partition point (begin or end
    // when no split is found).
    uint32_t sahSplit(uint32_t begin, uint32_t end, const Box& cbox) {
        dvec3 e = cbox.hi - cbox.lo;
        int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
        if (!(e[axis] > 0.0)) return begin;
        const double scale = kBins / e[axis];
        auto binOf = [&](uint32_t t) {
            int b = int((centroids[t][axis] - cbox.lo[axis]) * scale);
            return std::clamp(b, 0, kBins - 1);
        };
        std::array<Box, kBins> bins;
        std::array<uint32_t, kBins> counts{};
        bins.fill(emptyBox());
        for (uint32_t i = begin; i < end; ++i) {
            int b = binOf(order[i]);
            grow(bins[b], triBoxes[order[i]]);
            counts[b]++;
        }
        std::array<double, kBins> rightCost{};
        Box acc = emptyBox();
        uint32_t accN = 0;
        for (int b = kBins - 1; b > 0; --b) {
            grow(acc, bins[b]);
            accN += counts[b];
            rightCost[b] = accN ? halfArea(acc) * accN : 0.0;
        }
        double best = std::numeric_limits<double>::infinity();
        int bestBin = -1;
        acc = emptyBox();
        accN = 0;
        for (int b = 1; b < kBins; ++b) {
            grow(acc, bins[b - 1]);
            accN += counts[b - 1];
            if (accN == 0 || accN == end - begin) continue;
            double cost = halfArea(acc) * accN + rightCost[b];
            if (cost < best) {
                best = cost;
                bestBin = b;
            }
        }
        if (bestBin < 0) return begin;
        auto it = std::partition(order.begin() + begin, order.begin() + end,
                                 [&](uint32_t t) { return binOf(t) < bestBin; });
        return uint32_t(it - order.begin());
    }
};

// Rounds to the float at or below (down) or at or above (up) x.
float floatDown(double x) {
    float f = float(x);
    return double(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float floatUp(double x) {
    float f = float(x);
    return double(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

// Sign of the edge function E(P, Q) = Qx*Py - Qy*Px of the projected vertices P, Q (the ray at the
// 2D origin). E(Q, P) is exactly -E(P, Q) in floating point (products commute, a - b = -(b - a)),
// so two triangles sharing an edge see exactly opposite signs. An exact zero is refined: first
// the exact sign of the two products (their rounding errors via fma), then, if the products are
// exactly equal, a symbolic perturbation of the ray to (eps, eps^2), which is antisymmetric too.
int edgeSign(double px, double py, double qx, double qy, double& e) {
    double a = qx * py, b = qy * px;
    e = a - b;
    if (e != 0.0) return e > 0.0 ? 1 : -1;
    double d = std::fma(qx, py, -a) - std::fma(qy, px, -b);
    if (d != 0.0) return d > 0.0 ? 1 : -1;
    if (qy != py) return qy > py ? 1 : -1;
    if (px != qx) return px > qx ? 1 : -1;
    return 0;  // a degenerate projected edge: its triangles have no area seen along the ray
}

}  // namespace

void validateHullSurface(const HullSurface& s, const std::string& what) {
    if (s.triangles.empty()) fail(what, ": the surface has no triangles");
    const size_t nv = s.vertices.size();
    for (size_t i = 0; i < nv; ++i) {
        const dvec3& v = s.vertices[i];
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            fail(what, ": vertex ", i, " is not finite");
    }
    // Directed edges (a, b) keyed by the undirected pair; each undirected edge of a closed,
    // consistently oriented 2-manifold appears exactly twice, once in each direction.
    struct Edge {
        uint32_t lo, hi, tri;
        bool forward;  // a < b
    };
    std::vector<Edge> edges;
    edges.reserve(s.triangles.size() * 3);
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        const glm::uvec3& tri = s.triangles[t];
        for (int k = 0; k < 3; ++k)
            if (tri[k] >= nv)
                fail(what, ": triangle ", t, " references vertex ", tri[k], " but there are only ",
                     nv, " vertices");
        if (tri.x == tri.y || tri.y == tri.z || tri.z == tri.x)
            fail(what, ": triangle ", t, " is degenerate (repeated vertex ", tri.x, " ", tri.y, " ",
                 tri.z, ")");
        dvec3 n = glm::cross(s.vertices[tri.y] - s.vertices[tri.x],
                             s.vertices[tri.z] - s.vertices[tri.x]);
        if (glm::dot(n, n) == 0.0) fail(what, ": triangle ", t, " has zero area");
        for (int k = 0; k < 3; ++k) {
            uint32_t a = tri[k], b = tri[(k + 1) % 3];
            edges.push_back({std::min(a, b), std::max(a, b), uint32_t(t), a < b});
        }
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
        return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.tri < y.tri);
    });
    size_t open = 0, nonManifold = 0, flipped = 0;
    std::string firstOpen, firstNonManifold, firstFlipped;
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
        size_t uses = j - i;
        std::string name = cat("edge (", edges[i].lo, ", ", edges[i].hi, ")");
        if (uses == 1) {
            if (open++ == 0) firstOpen = cat(name, " of triangle ", edges[i].tri);
        } else if (uses > 2) {
            // Two sheets of the boundary may touch along an edge (tets of a mesh that meet only
            // there): fine when every use one way is matched by one the other way, since the
            // in/out pairing of pairHits counts crossings. Otherwise the surface is non-manifold.
            size_t forward = 0;
            for (size_t k = i; k < j; ++k) forward += edges[k].forward ? 1 : 0;
            if (uses % 2 != 0 || 2 * forward != uses)
                if (nonManifold++ == 0)
                    firstNonManifold = cat(name, " used by ", uses, " triangles");
        } else if (edges[i].forward == edges[i + 1].forward) {
            if (flipped++ == 0)
                firstFlipped = cat(name, " of triangles ", edges[i].tri, " and ", edges[i + 1].tri);
        }
        i = j;
    }
    if (open)
        fail(what, ": the surface is open: ", open, " edge(s) belong to one triangle only, first ",
             firstOpen);
    if (nonManifold)
        fail(what, ": the surface is non-manifold: ", nonManifold,
             " edge(s) are shared by more than two triangles without pairing up in opposite "
             "directions, first ", firstNonManifold);
    if (flipped)
        fail(what, ": the orientation is inconsistent: ", flipped,
             " edge(s) run the same way in both triangles, first ", firstFlipped);
    // Enclosed volume by the divergence theorem (about the centroid of the vertices, to keep it
    // accurate far from the origin): negative means the normals point inwards.
    dvec3 c(0.0);
    for (const dvec3& v : s.vertices) c += v;
    c /= double(nv);
    double volume = 0.0;
    for (const glm::uvec3& t : s.triangles)
        volume += glm::dot(s.vertices[t.x] - c,
                           glm::cross(s.vertices[t.y] - c, s.vertices[t.z] - c));
    volume /= 6.0;
    if (!(volume > 0.0))
        fail(what, ": the surface is oriented inwards (enclosed volume ", volume,
             "); triangles must wind counter-clockwise seen from outside");
}

Hull::Hull(HullSurface surface, const std::string& what) : m_surface(std::move(surface)) {
    double t0 = nowMs();
    validateHullSurface(m_surface, what);
    m_stats.validateMs = nowMs() - t0;
    build(what);
}

std::unique_ptr<Hull> Hull::part(const HullSurface& whole, const Box& region) {
    HullSurface s;
    std::vector<uint32_t> index(whole.vertices.size(), ~0u);
    for (const glm::uvec3& tri : whole.triangles) {
        Box box = emptyBox();
        for (int k = 0; k < 3; ++k) grow(box, whole.vertices[tri[k]]);
        if (box.lo.x > region.hi.x || box.hi.x < region.lo.x || box.lo.y > region.hi.y ||
            box.hi.y < region.lo.y || box.lo.z > region.hi.z || box.hi.z < region.lo.z)
            continue;
        glm::uvec3 t;
        for (int k = 0; k < 3; ++k) {
            uint32_t& v = index[tri[k]];
            if (v == ~0u) {
                v = uint32_t(s.vertices.size());
                s.vertices.push_back(whole.vertices[tri[k]]);
            }
            t[k] = v;
        }
        s.triangles.push_back(t);
    }
    if (s.triangles.empty()) return nullptr;
    std::unique_ptr<Hull> h(new Hull());
    h->m_surface = std::move(s);
    h->build("a part of a hull");
    return h;
}

void Hull::build(const std::string& what) {
    const double t1 = nowMs();
    const size_t n = m_surface.triangles.size();
    if (n >= (size_t(1) << (32 - VMLS_HULL_COUNT_BITS)))
        fail(what, ": too many triangles (", n, ")");
    Box all = emptyBox();
    double maxAbs = 0.0;
    for (const dvec3& v : m_surface.vertices) {
        grow(all, v);
        maxAbs = std::max({maxAbs, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    }
    // Covers the float rounding of the vertices on the GPU (half an ulp, ~6e-8 |v|) with margin.
    double pad = 1e-6 * glm::length(all.hi - all.lo) + 1e-6 * maxAbs;
    m_order.resize(n);
    m_nodes.reserve(2 * (n / kLeafSize) + 1);
    Builder b{m_surface, {}, {}, m_order, m_nodes, pad};
    b.triBoxes.resize(n);
    b.centroids.resize(n);
    for (size_t t = 0; t < n; ++t) {
        const glm::uvec3& tri = m_surface.triangles[t];
        Box box = emptyBox();
        for (int k = 0; k < 3; ++k) grow(box, m_surface.vertices[tri[k]]);
        b.triBoxes[t] = box;
        b.centroids[t] = 0.5 * (box.lo + box.hi);
        m_order[t] = uint32_t(t);
    }
    b.build(0, uint32_t(n), 0);
    // Miss links, from the back: a leaf's is the next node, an inner node's its right child's.
    for (size_t i = m_nodes.size(); i-- > 0;) {
        BvhNode& node = m_nodes[i];
        node.miss = node.count > 0 ? uint32_t(i + 1) : m_nodes[node.index].miss;
        if (node.miss == m_nodes.size()) node.miss = 0;
    }
    m_stats.buildMs = nowMs() - t1;
    m_stats.nodes = uint32_t(m_nodes.size());
    m_stats.leaves = b.leaves;
    m_stats.depth = b.maxDepth;
    m_stats.gpuBytes = m_nodes.size() * VMLS_HULL_NODE_TEXELS * sizeof(glm::uvec4) +
                       n * VMLS_HULL_TRIANGLE_TEXELS * sizeof(vec4);
    if (m_stats.depth > kMaxDepth) fail("internal: BVH depth ", m_stats.depth, " over ", kMaxDepth);
}

bool isBoxBoundary(const HullSurface& s, const Box& box) {
    const dvec3 e = box.hi - box.lo;
    if (!(e.x > 0.0 && e.y > 0.0 && e.z > 0.0)) return false;
    const double tol = 1e-9 * glm::length(e);
    double volume = 0.0;
    for (const glm::uvec3& t : s.triangles) {
        const dvec3 &a = s.vertices[t.x], &b = s.vertices[t.y], &c = s.vertices[t.z];
        bool onFace = false;
        for (int k = 0; k < 3 && !onFace; ++k)
            for (double plane : {box.lo[k], box.hi[k]})
                onFace = onFace || (std::abs(a[k] - plane) <= tol && std::abs(b[k] - plane) <= tol &&
                                    std::abs(c[k] - plane) <= tol);
        if (!onFace) return false;
        volume += glm::dot(a - box.lo, glm::cross(b - box.lo, c - box.lo)) / 6.0;
    }
    const double boxVolume = e.x * e.y * e.z;
    return std::abs(volume - boxVolume) <= 1e-9 * boxVolume;
}

HullGpuData Hull::gpuData(const dvec3& origin) const {
    HullGpuData d;
    d.nodes.reserve(m_nodes.size() * VMLS_HULL_NODE_TEXELS);
    for (const BvhNode& node : m_nodes) {
        vec3 lo, hi;
        for (int k = 0; k < 3; ++k) {
            lo[k] = floatDown(node.box.lo[k] - origin[k]);
            hi[k] = floatUp(node.box.hi[k] - origin[k]);
        }
        d.nodes.push_back(shared::hullNodeTexel0(lo, node.miss));
        d.nodes.push_back(shared::hullNodeTexel1(hi, node.count > 0 ? node.index : 0u, node.count));
    }
    d.triangles.reserve(m_order.size() * VMLS_HULL_TRIANGLE_TEXELS);
    for (uint32_t t : m_order)
        for (int k = 0; k < 3; ++k)
            d.triangles.emplace_back(vec3(m_surface.vertices[m_surface.triangles[t][k]] - origin), 0.0f);
    return d;
}

RaySpace makeRaySpace(const dvec3& origin, const dvec3& dir) {
    RaySpace r;
    dvec3 a = glm::abs(dir);
    r.kz = 0;
    if (a.y > a[r.kz]) r.kz = 1;
    if (a.z > a[r.kz]) r.kz = 2;
    r.kx = (r.kz + 1) % 3;
    r.ky = (r.kx + 1) % 3;
    // Keeps the winding of the projected triangles (a mirrored frame would flip every sign).
    if (dir[r.kz] < 0.0) std::swap(r.kx, r.ky);
    r.sx = dir[r.kx] / dir[r.kz];
    r.sy = dir[r.ky] / dir[r.kz];
    r.sz = 1.0 / dir[r.kz];
    r.origin = origin;
    return r;
}

bool intersectTriangle(const RaySpace& r, const dvec3& v0, const dvec3& v1, const dvec3& v2,
                       double& t, bool& entering) {
    // Each vertex is sheared into ray space on its own, so a vertex shared by two triangles gets
    // bit-identical 2D coordinates in both.
    auto project = [&](const dvec3& v) {
        dvec3 a = v - r.origin;
        return dvec3(a[r.kx] - r.sx * a[r.kz], a[r.ky] - r.sy * a[r.kz], r.sz * a[r.kz]);
    };
    dvec3 A = project(v0), B = project(v1), C = project(v2);
    double U, V, W;
    int su = edgeSign(B.x, B.y, C.x, C.y, U);
    int sv = edgeSign(C.x, C.y, A.x, A.y, V);
    int sw = edgeSign(A.x, A.y, B.x, B.y, W);
    if (su == 0 || su != sv || su != sw) return false;
    double det = U + V + W;
    double T = U * A.z + V * B.z + W * C.z;
    // All of U, V, W share the sign, so det is 0 only for a triangle of (almost) no projected
    // area whose edge signs were decided by the refinement; any of its depths will do.
    t = det != 0.0 ? T / det : (A.z + B.z + C.z) / 3.0;
    if (!(t >= 0.0)) return false;
    // U, V, W > 0: the triangle winds clockwise seen along the ray, its outward normal faces the
    // ray (dot(n, dir) < 0): the ray enters.
    entering = su > 0;
    return true;
}

namespace {

bool boxHit(const Box& b, const dvec3& o, const dvec3& invDir) {
    dvec3 t0 = (b.lo - o) * invDir, t1 = (b.hi - o) * invDir;
    dvec3 tmin = glm::min(t0, t1), tmax = glm::max(t0, t1);
    double tNear = std::max({tmin.x, tmin.y, tmin.z, 0.0});
    double tFar = std::min({tmax.x, tmax.y, tmax.z});
    return tNear <= tFar;
}

// 1/d with zeros replaced by a huge finite value of the same sign, so the slab products never
// form 0 * inf (the padded boxes keep the ray strictly inside in that axis when it touches them).
dvec3 safeInverse(const dvec3& d) {
    dvec3 inv;
    for (int k = 0; k < 3; ++k) inv[k] = d[k] != 0.0 ? 1.0 / d[k] : std::copysign(1e300, d[k]);
    return inv;
}

void sortHits(std::vector<HullHit>& hits) {
    std::sort(hits.begin(), hits.end(), [](const HullHit& a, const HullHit& b) {
        return a.t != b.t ? a.t < b.t : a.triangle < b.triangle;
    });
}

}  // namespace

std::vector<HullHit> hullHits(const Hull& hull, const dvec3& origin, const dvec3& dir) {
    std::vector<HullHit> hits;
    const RaySpace r = makeRaySpace(origin, dir);
    const dvec3 inv = safeInverse(dir);
    const auto& nodes = hull.nodes();
    const auto& order = hull.triangleOrder();
    const auto& s = hull.surface();
    // The walk of lib/hull.glsl: next node where a box is hit, the miss link where it is missed
    // or a leaf is done.
    uint32_t node = 0;
    do {
        const BvhNode& n = nodes[node];
        if (boxHit(n.box, origin, inv)) {
            if (n.count == 0) {
                ++node;
                continue;
            }
            for (uint32_t i = n.index; i < n.index + n.count; ++i) {
                const glm::uvec3& tri = s.triangles[order[i]];
                HullHit h;
                if (intersectTriangle(r, s.vertices[tri.x], s.vertices[tri.y], s.vertices[tri.z],
                                      h.t, h.entering)) {
                    h.triangle = order[i];
                    hits.push_back(h);
                }
            }
        }
        node = n.miss;
    } while (node != 0);
    sortHits(hits);
    return hits;
}

std::vector<HullHit> hullHitsBruteForce(const HullSurface& s, const dvec3& origin,
                                        const dvec3& dir) {
    std::vector<HullHit> hits;
    const RaySpace r = makeRaySpace(origin, dir);
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        const glm::uvec3& tri = s.triangles[t];
        HullHit h;
        if (intersectTriangle(r, s.vertices[tri.x], s.vertices[tri.y], s.vertices[tri.z], h.t,
                              h.entering)) {
            h.triangle = uint32_t(t);
            hits.push_back(h);
        }
    }
    sortHits(hits);
    return hits;
}

std::vector<Interval> pairHits(const std::vector<HullHit>& hits) {
    // Depth = how many times the origin is enclosed (0 or 1 for a closed surface): crossings
    // ahead of it leave once more than they enter. Walking the hits, an interval opens when the
    // depth rises to 1 and closes when it falls to 0, so coincident hits in either order, and
    // nested or touching components, give the union.
    int depth = 0;
    for (const HullHit& h : hits) depth += h.entering ? -1 : 1;
    std::vector<Interval> out;
    double open = 0.0;
    for (const HullHit& h : hits) {
        if (h.entering) {
            if (++depth == 1) open = h.t;
        } else if (depth-- == 1) {
            if (!(h.t > open)) continue;  // zero length
            if (!out.empty() && out.back().tOut >= open)
                out.back().tOut = h.t;  // leave and re-enter at the same point
            else
                out.push_back({open, h.t});
        }
    }
    return out;
}

std::vector<Interval> hullIntervals(const Hull& hull, const dvec3& origin, const dvec3& dir) {
    return pairHits(hullHits(hull, origin, dir));
}

}  // namespace vmls
