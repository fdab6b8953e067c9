// A strongly stretched, smoothly warped curvilinear grid with each sample's one-ring: synthetic
// anisotropic data with a known field, for the ellipsoid tests and the anisotropy study.
#pragma once

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "points/point_set.h"

namespace vmls {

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

/// The grid of `dims` samples with cells about 1 x h x h (h = 1 / aspect) and values field(x).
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

}  // namespace vmls
