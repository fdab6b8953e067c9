// Rays shared by the CPU and GPU hull tests: rays aimed exactly at vertices and edge points, and
// comparison of interval lists.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "hull/hull.h"

namespace vmls::testing {

struct TestRay {
    dvec3 origin, dir;
};

/// Directions with integer components in -2..2 (not all 0): the largest |component| is 1 or 2,
/// so the ray-space shear factors are exact and a ray aimed at a vertex has projected
/// coordinates exactly 0 there (edge functions exactly 0: the tie rules decide).
inline std::vector<dvec3> latticeDirections() {
    std::vector<dvec3> dirs;
    for (int x = -2; x <= 2; ++x)
        for (int y = -2; y <= 2; ++y)
            for (int z = -2; z <= 2; ++z)
                if (x || y || z) dirs.emplace_back(x, y, z);
    return dirs;
}

/// Every vertex and the points at 1/4, 1/2, 3/4 (and 1/8 on the first) of every edge.
inline std::vector<dvec3> vertexAndEdgeTargets(const HullSurface& s) {
    std::vector<dvec3> targets = s.vertices;
    std::set<std::pair<uint32_t, uint32_t>> edges;
    for (const auto& t : s.triangles)
        for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    bool first = true;
    for (auto [a, b] : edges) {
        const dvec3 &p = s.vertices[a], &q = s.vertices[b];
        for (double u : {0.25, 0.5, 0.75}) targets.push_back(p + u * (q - p));
        if (first) targets.push_back(p + 0.125 * (q - p));
        first = false;
    }
    return targets;
}

/// Rays through each target from each direction, from origin = target - 4 dir: with dyadic
/// targets (float-exact vertices on a power-of-two grid) origin and dir are exact in float too,
/// and the ray passes exactly through the target at t = 4.
inline std::vector<TestRay> aimedRays(const HullSurface& s) {
    std::vector<TestRay> rays;
    for (const dvec3& target : vertexAndEdgeTargets(s))
        for (const dvec3& d : latticeDirections()) rays.push_back({target - 4.0 * d, d});
    return rays;
}

/// Intervals longer than minLength (comparisons of a faceted shape with a slightly different one
/// disagree on slivers at grazing incidence).
inline std::vector<Interval> longerThan(const std::vector<Interval>& v, double minLength) {
    std::vector<Interval> out;
    for (const auto& i : v)
        if (i.tOut - i.tIn > minLength) out.push_back(i);
    return out;
}

/// Gaps below `eps` closed, then intervals below `eps` dropped: what two slightly different
/// facetings of one shape (quantized vertices) agree on.
inline std::vector<Interval> coarse(const std::vector<Interval>& v, double eps) {
    std::vector<Interval> merged;
    for (const auto& i : v) {
        if (!merged.empty() && i.tIn - merged.back().tOut < eps) merged.back().tOut = i.tOut;
        else merged.push_back(i);
    }
    return longerThan(merged, eps);
}

/// Empty if equal within tol * (1 + t); else a description (also when an end is NaN).
inline std::string compareIntervals(const std::vector<Interval>& got,
                                    const std::vector<Interval>& want, double tol) {
    if (got.size() != want.size()) return cat(got.size(), " intervals, expected ", want.size());
    for (size_t i = 0; i < got.size(); ++i) {
        if (!(std::abs(got[i].tIn - want[i].tIn) <= tol * (1.0 + std::abs(want[i].tIn))) ||
            !(std::abs(got[i].tOut - want[i].tOut) <= tol * (1.0 + std::abs(want[i].tOut))))
            return cat("interval ", i, " is [", got[i].tIn, ", ", got[i].tOut, "], expected [",
                       want[i].tIn, ", ", want[i].tOut, "]");
    }
    return {};
}

/// A double or a leak: the origin's depth, and the depth after each group of crossings at one
/// point (an exact hit of a vertex may give several, e.g. leave, enter, leave), must be 0 or 1.
inline bool depthInconsistent(const std::vector<HullHit>& hits) {
    int depth = 0;
    for (const HullHit& h : hits) depth += h.entering ? -1 : 1;
    if (depth != 0 && depth != 1) return true;
    for (size_t i = 0; i < hits.size();) {
        size_t j = i;
        while (j < hits.size() && std::abs(hits[j].t - hits[i].t) <= 1e-9 * (1.0 + hits[i].t)) {
            depth += hits[j].entering ? 1 : -1;
            ++j;
        }
        if (depth != 0 && depth != 1) return true;
        i = j;
    }
    return false;
}

}  // namespace vmls::testing
