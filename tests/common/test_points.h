// Scattered point sets shared by the CPU and GPU tests of the octree and MLS over points.
#pragma once

#include <cmath>
#include <functional>
#include <random>

#include "points/point_set.h"

namespace vmls::testing {

// n samples: uniform in the unit cube, or clustered (a dense ball inside a sparse cube), with
// the value of a linear field.
inline PointSet makePoints(size_t n, bool clustered, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 0.08);
    PointSet p;
    for (size_t i = 0; i < n; ++i) {
        dvec3 x = clustered && i % 2 ? dvec3(0.3) + dvec3(g(rng), g(rng), g(rng))
                                     : dvec3(u(rng), u(rng), u(rng));
        p.positions.push_back(x);
        p.values.push_back(float(0.5 + 0.25 * x.x - 0.125 * x.y + 0.375 * x.z));
    }
    return p;
}

// Jittered lattice samples (well spread, like mesh vertices) of a linear field.
inline PointSet jitteredLattice(uint32_t n, double jitter, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-jitter, jitter);
    PointSet p;
    for (uint32_t k = 0; k < n; ++k)
        for (uint32_t j = 0; j < n; ++j)
            for (uint32_t i = 0; i < n; ++i) {
                dvec3 x = (dvec3(i, j, k) + dvec3(u(rng), u(rng), u(rng))) / double(n - 1);
                p.positions.push_back(x);
                p.values.push_back(float(2.0 + 0.5 * x.x - 0.25 * x.y + 0.125 * x.z));
            }
    return p;
}

// A strongly stretched curvilinear grid: cells about 1 x h x h with h = 1 / aspect, warped by
// smooth sines (positive Jacobian), with each sample's one-ring (its index neighbours).
struct StretchedGrid {
    uvec3 dims;
    double aspect;
    PointSet points;
    std::vector<std::vector<uint32_t>> rings;

    // World position of index coordinates u (fractional between samples).
    dvec3 at(const dvec3& u) const {
        const double h = 1.0 / aspect;
        return {u.x + 0.3 * std::sin(0.35 * u.y),
                h * u.y + 0.4 * h * std::sin(0.5 * u.x),
                h * u.z * (1.0 + 0.02 * u.x) + 0.2 * h * std::sin(0.3 * u.y)};
    }
    // n query points at random index coordinates at least `margin` samples inside.
    std::vector<dvec3> interiorPoints(size_t n, double margin, uint32_t seed) const {
        std::mt19937 rng(seed);
        std::vector<dvec3> out;
        for (size_t q = 0; q < n; ++q) {
            dvec3 u;
            for (int a = 0; a < 3; ++a)
                u[a] = std::uniform_real_distribution<double>(margin, dims[a] - 1 - margin)(rng);
            out.push_back(at(u));
        }
        return out;
    }
};

inline StretchedGrid stretchedGrid(uvec3 dims, double aspect,
                                   const std::function<double(const dvec3&)>& field) {
    StretchedGrid g{dims, aspect, {}, {}};
    auto index = [&](uint32_t i, uint32_t j, uint32_t k) { return i + dims.x * (j + dims.y * k); };
    for (uint32_t k = 0; k < dims.z; ++k)
        for (uint32_t j = 0; j < dims.y; ++j)
            for (uint32_t i = 0; i < dims.x; ++i) {
                dvec3 x = g.at(dvec3(i, j, k));
                g.points.positions.push_back(x);
                g.points.values.push_back(float(field(x)));
                std::vector<uint32_t> ring;
                if (i > 0) ring.push_back(index(i - 1, j, k));
                if (i + 1 < dims.x) ring.push_back(index(i + 1, j, k));
                if (j > 0) ring.push_back(index(i, j - 1, k));
                if (j + 1 < dims.y) ring.push_back(index(i, j + 1, k));
                if (k > 0) ring.push_back(index(i, j, k - 1));
                if (k + 1 < dims.z) ring.push_back(index(i, j, k + 1));
                g.rings.push_back(std::move(ring));
            }
    return g;
}

}  // namespace vmls::testing
