// Scattered point sets shared by the CPU and GPU tests of the octree and MLS over points.
#pragma once

#include <random>

#include "points/point_set.h"
#include "support/stretched_grid.h"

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

// The stretched curvilinear grid of src/points/stretched_grid.h.
using vmls::StretchedGrid;
using vmls::stretchedGrid;

}  // namespace vmls::testing
