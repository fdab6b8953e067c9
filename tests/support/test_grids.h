// Small regular grids and random points shared by the CPU and GPU tests.
#pragma once

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "volume/regular_grid.h"

namespace vmls::testing {

/// A grid with the samples field(position), x fastest.
template <class F>
RegularGrid gridOf(uvec3 dims, dvec3 origin, dvec3 spacing, F&& field) {
    return sampleGrid(dims, origin, spacing, std::forward<F>(field));
}

// A quadratic with all 10 monomials; dyadic coefficients on a dyadic grid, so that the float
// samples hold the exact field.
struct Quadratic {
    double c = 2.0;
    dvec3 a{0.5, -0.25, 0.125};
    dvec3 diag{0.375, -0.25, 0.125};  // xx, yy, zz
    dvec3 off{0.5, -0.375, 0.25};     // xy, yz, zx
    double operator()(const dvec3& x) const {
        return c + glm::dot(a, x) + glm::dot(diag, x * x) +
               glm::dot(off, dvec3(x.x * x.y, x.y * x.z, x.z * x.x));
    }
    dvec3 gradient(const dvec3& x) const {
        return a + 2.0 * diag * x +
               dvec3(off.x * x.y + off.z * x.z, off.x * x.x + off.y * x.z,
                     off.y * x.y + off.z * x.x);
    }
};

/// n points uniform in the box.
inline std::vector<dvec3> randomPoints(const Box& box, size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<dvec3> pts;
    for (size_t i = 0; i < n; ++i)
        pts.push_back(box.lo + dvec3(u(rng), u(rng), u(rng)) * (box.hi - box.lo));
    return pts;
}

}  // namespace vmls::testing
