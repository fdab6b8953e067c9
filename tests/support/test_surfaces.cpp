// Test surfaces: cube, torus, voxel unions, icosphere, and their analytic intervals.
#include "support/test_surfaces.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace vmls {

HullSurface cubeSurface(const dvec3& lo, const dvec3& hi) {
    HullSurface s;
    for (int i = 0; i < 8; ++i)
        s.vertices.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    // Quads wound counter-clockwise seen from outside.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        s.triangles.emplace_back(q[0], q[1], q[2]);
        s.triangles.emplace_back(q[0], q[2], q[3]);
    }
    return s;
}

HullSurface torusSurface(double R, double r, uint32_t nu, uint32_t nv) {
    HullSurface s;
    const double pi2 = 2.0 * std::numbers::pi;
    for (uint32_t i = 0; i < nu; ++i)
        for (uint32_t j = 0; j < nv; ++j) {
            double u = pi2 * i / nu, v = pi2 * j / nv;
            double rho = R + r * std::cos(v);
            s.vertices.emplace_back(rho * std::cos(u), rho * std::sin(u), r * std::sin(v));
        }
    auto id = [&](uint32_t i, uint32_t j) { return (i % nu) * nv + (j % nv); };
    // d/du x d/dv points outwards, so (i,j) -> (i+1,j) -> (i+1,j+1) winds counter-clockwise.
    for (uint32_t i = 0; i < nu; ++i)
        for (uint32_t j = 0; j < nv; ++j) {
            uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
            s.triangles.emplace_back(a, b, c);
            s.triangles.emplace_back(a, c, d);
        }
    return s;
}

std::vector<glm::ivec3> uShapeVoxels() {
    return {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 2, 0}, {2, 1, 0}, {2, 2, 0}};
}

HullSurface voxelSurface(const std::vector<glm::ivec3>& voxels, double cell) {
    auto key = [](glm::ivec3 p) { return std::array<int, 3>{p.x, p.y, p.z}; };
    std::map<std::array<int, 3>, int> occupied;
    for (const auto& v : voxels) occupied[key(v)] = 1;
    HullSurface s;
    std::map<std::array<int, 3>, uint32_t> vertexIds;
    auto vertex = [&](glm::ivec3 p) {
        auto [it, added] = vertexIds.try_emplace(key(p), uint32_t(s.vertices.size()));
        if (added) s.vertices.push_back(dvec3(p) * cell);
        return it->second;
    };
    for (const auto& v : voxels)
        for (int axis = 0; axis < 3; ++axis)
            for (int side = 0; side < 2; ++side) {
                glm::ivec3 n(0);
                n[axis] = side ? 1 : -1;
                if (occupied.count(key(v + n))) continue;
                int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
                glm::ivec3 base = v;
                base[axis] += side;
                glm::ivec3 e1(0), e2(0);
                e1[a1] = 1;
                e2[a2] = 1;
                // e1 x e2 = +axis: counter-clockwise from outside on the + side, reversed on -.
                glm::ivec3 p0 = base, p1 = base + e1, p2 = base + e1 + e2, p3 = base + e2;
                uint32_t q[4] = {vertex(p0), vertex(p1), vertex(p2), vertex(p3)};
                if (side) {
                    s.triangles.emplace_back(q[0], q[1], q[2]);
                    s.triangles.emplace_back(q[0], q[2], q[3]);
                } else {
                    s.triangles.emplace_back(q[0], q[2], q[1]);
                    s.triangles.emplace_back(q[0], q[3], q[2]);
                }
            }
    return s;
}

HullSurface icosphereSurface(double radius, uint32_t levels) {
    const double p = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<dvec3> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                            {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                            {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
    std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (uint32_t l = 0; l < levels; ++l) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            auto k = std::minmax(a, b);
            auto [it, added] = mid.try_emplace({k.first, k.second}, uint32_t(v.size()));
            if (added) v.push_back(0.5 * (v[a] + v[b]));
            return it->second;
        };
        std::vector<glm::uvec3> next;
        for (const auto& t : f) {
            uint32_t a = midpoint(t.x, t.y), b = midpoint(t.y, t.z), c = midpoint(t.z, t.x);
            next.insert(next.end(), {{t.x, a, c}, {t.y, b, a}, {t.z, c, b}, {a, b, c}});
        }
        f = std::move(next);
    }
    HullSurface s;
    for (auto& x : v) s.vertices.push_back(glm::normalize(x) * radius);
    for (auto& t : f) {
        const dvec3 &a = s.vertices[t.x], &b = s.vertices[t.y], &c = s.vertices[t.z];
        if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0.0) std::swap(t.y, t.z);
        s.triangles.push_back(t);
    }
    return s;
}

HullSurface quantized(HullSurface s, double grid) {
    for (dvec3& v : s.vertices)
        v = grid > 0.0 ? glm::round(v / grid) * grid : dvec3(vec3(v));
    return s;
}

HullSurface readOff(const std::string& path) {
    std::ifstream in(path);
    if (!in) fail(path, ": cannot open");
    // Comments (#) are stripped; the header may share the line with the counts.
    std::stringstream text;
    for (std::string line; std::getline(in, line);) text << line.substr(0, line.find('#')) << '\n';
    std::string magic;
    text >> magic;
    if (magic.rfind("OFF", 0) != 0) fail(path, ": not an OFF file (no OFF header)");
    if (magic.size() > 3) text.str(magic.substr(3) + text.str().substr(size_t(text.tellg())));
    size_t nv = 0, nf = 0, ne = 0;
    if (!(text >> nv >> nf >> ne)) fail(path, ": missing vertex/face counts");
    HullSurface s;
    for (size_t i = 0; i < nv; ++i) {
        dvec3 p;
        if (!(text >> p.x >> p.y >> p.z)) fail(path, ": vertex ", i, " is incomplete");
        s.vertices.push_back(p);
    }
    for (size_t i = 0; i < nf; ++i) {
        size_t k = 0;
        if (!(text >> k) || k < 3) fail(path, ": face ", i, " is not a polygon");
        std::vector<uint32_t> ids(k);
        for (auto& id : ids)
            if (!(text >> id)) fail(path, ": face ", i, " is incomplete");
        for (size_t j = 1; j + 1 < k; ++j) s.triangles.emplace_back(ids[0], ids[j], ids[j + 1]);
    }
    return s;
}

namespace {

// Clips [t0, t1] by a*t + b >= 0; returns false when empty.
bool clipHalf(double a, double b, double& t0, double& t1) {
    if (a == 0.0) return b >= 0.0;
    double t = -b / a;
    if (a > 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    return t0 <= t1;
}

std::vector<Interval> mergeSorted(std::vector<Interval> v, double eps) {
    std::sort(v.begin(), v.end(), [](const Interval& a, const Interval& b) { return a.tIn < b.tIn; });
    std::vector<Interval> out;
    for (const Interval& i : v) {
        if (!(i.tOut > i.tIn)) continue;
        if (!out.empty() && i.tIn <= out.back().tOut + eps) out.back().tOut = std::max(out.back().tOut, i.tOut);
        else out.push_back(i);
    }
    return out;
}

}  // namespace

std::vector<Interval> boxIntervals(const dvec3& lo, const dvec3& hi, const dvec3& o,
                                   const dvec3& d) {
    double t0 = 0.0, t1 = 1e300;
    for (int k = 0; k < 3; ++k)
        if (!clipHalf(d[k], o[k] - lo[k], t0, t1) || !clipHalf(-d[k], hi[k] - o[k], t0, t1))
            return {};
    if (!(t1 > t0)) return {};
    return {{t0, t1}};
}

std::vector<Interval> voxelIntervals(const std::vector<glm::ivec3>& voxels, double cell,
                                     const dvec3& o, const dvec3& d) {
    std::vector<Interval> all;
    for (const auto& v : voxels)
        for (const Interval& i : boxIntervals(dvec3(v) * cell, dvec3(v + 1) * cell, o, d))
            all.push_back(i);
    return mergeSorted(all, 0.0);
}

std::vector<Interval> torusIntervals(double R, double r, uint32_t nu, uint32_t nv, const dvec3& o,
                                     const dvec3& d) {
    const double pi2 = 2.0 * std::numbers::pi;
    const double c = std::cos(std::numbers::pi / nu);
    std::vector<dvec2> poly;  // the cross-section (rho along the wedge's mid-direction, z)
    for (uint32_t j = 0; j < nv; ++j) {
        double v = pi2 * j / nv;
        poly.emplace_back((R + r * std::cos(v)) * c, r * std::sin(v));
    }
    std::vector<Interval> all;
    for (uint32_t i = 0; i < nu; ++i) {
        double u0 = pi2 * i / nu, u1 = pi2 * (i + 1) / nu, um = 0.5 * (u0 + u1);
        double t0 = 0.0, t1 = 1e300;
        // Wedge: cross(e0, p).z >= 0 and cross(p, e1).z >= 0.
        auto crossZ = [](double ax, double ay, double bx, double by) { return ax * by - ay * bx; };
        double c0 = std::cos(u0), s0 = std::sin(u0), c1 = std::cos(u1), s1 = std::sin(u1);
        if (!clipHalf(crossZ(c0, s0, d.x, d.y), crossZ(c0, s0, o.x, o.y), t0, t1)) continue;
        if (!clipHalf(crossZ(d.x, d.y, c1, s1), crossZ(o.x, o.y, c1, s1), t0, t1)) continue;
        // (rho', z) = (dot(p, m), p.z) is linear in t; the polygon is convex, counter-clockwise.
        double cm = std::cos(um), sm = std::sin(um);
        dvec2 q0(o.x * cm + o.y * sm, o.z), q1(d.x * cm + d.y * sm, d.z);
        bool ok = true;
        for (uint32_t j = 0; j < nv && ok; ++j) {
            dvec2 a = poly[j], b = poly[(j + 1) % nv], e = b - a;
            // Inside: cross(e, q - a) >= 0.
            ok = clipHalf(e.x * q1.y - e.y * q1.x, e.x * (q0.y - a.y) - e.y * (q0.x - a.x), t0, t1);
        }
        if (ok && t1 > t0) all.push_back({t0, t1});
    }
    return mergeSorted(all, 1e-12);
}

}  // namespace vmls
