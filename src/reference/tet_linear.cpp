#include "reference/tet_linear.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "points/ellipsoid_supports.h"

namespace vmls {
namespace {

/// The solid angle of the tet at vertex p (Van Oosterom and Strackee).
double solidAngle(const dvec3& p, const dvec3& a, const dvec3& b, const dvec3& c) {
    const dvec3 u = a - p, v = b - p, w = c - p;
    const double lu = glm::length(u), lv = glm::length(v), lw = glm::length(w);
    const double num = std::abs(glm::dot(u, glm::cross(v, w)));
    const double den = lu * lv * lw + glm::dot(u, v) * lw + glm::dot(u, w) * lv + glm::dot(v, w) * lu;
    return 2.0 * std::atan2(num, den);
}

}  // namespace

dvec4 barycentric(const dvec3& a, const dvec3& b, const dvec3& c, const dvec3& d, const dvec3& x) {
    const dvec3 e1 = b - a, e2 = c - a, e3 = d - a, r = x - a;
    const double det = glm::dot(e1, glm::cross(e2, e3));
    const double l1 = glm::dot(r, glm::cross(e2, e3)) / det;
    const double l2 = glm::dot(e1, glm::cross(r, e3)) / det;
    const double l3 = glm::dot(e1, glm::cross(e2, r)) / det;
    return {1.0 - l1 - l2 - l3, l1, l2, l3};
}

TetLinear TetLinear::build(const TetMesh& mesh) {
    if (mesh.tets.empty())
        fail(mesh.file.string(), ": method = \"tet_linear\" needs a tetrahedral mesh, but the file "
             "has scattered points only");
    TetLinear t;
    t.mesh = &mesh;
    const size_t n = mesh.points.size();
    std::vector<dvec3> sum(n, dvec3(0.0));
    std::vector<double> weight(n, 0.0);
    t.balls.positions.reserve(mesh.tets.size());
    for (const Tet& tet : mesh.tets) {
        const dvec3& a = mesh.points[tet[0]];
        const dvec3& b = mesh.points[tet[1]];
        const dvec3& c = mesh.points[tet[2]];
        const dvec3& d = mesh.points[tet[3]];
        // The tet's constant gradient g: g . (v - a) = f_v - f_a for v = b, c, d.
        const dvec3 e1 = b - a, e2 = c - a, e3 = d - a;
        const double det = glm::dot(e1, glm::cross(e2, e3));
        const double d1 = mesh.values[tet[1]] - mesh.values[tet[0]];
        const double d2 = mesh.values[tet[2]] - mesh.values[tet[0]];
        const double d3 = mesh.values[tet[3]] - mesh.values[tet[0]];
        const dvec3 g = (d1 * glm::cross(e2, e3) + d2 * glm::cross(e3, e1) + d3 * glm::cross(e1, e2)) / det;
        const std::array<dvec3, 4> v{a, b, c, d};
        for (int k = 0; k < 4; ++k) {
            const double w = solidAngle(v[size_t(k)], v[size_t((k + 1) % 4)],
                                        v[size_t((k + 2) % 4)], v[size_t((k + 3) % 4)]);
            sum[tet[size_t(k)]] += w * g;
            weight[tet[size_t(k)]] += w;
        }
        // The tet's Steiner circumellipsoid, (x - c)^T C^-1 (x - c) <= 3 with C the covariance of
        // its vertices: the smallest ellipsoid through them, so a sliver or needle of a stretched
        // mesh is referenced by the leaves it nears, not by all those its bounding ball reaches
        // (10x shorter leaf lists on the 100:1 cells of the blunt fin).
        const dvec3 centre = 0.25 * (a + b + c + d);
        glm::dmat3 cov(0.0);
        double radius = 0.0;
        for (const dvec3& p : v) {
            cov += 0.25 * glm::outerProduct(p - centre, p - centre);
            radius = std::max(radius, glm::length(p - centre));
        }
        dvec3 lambda;
        glm::dmat3 axes;
        symmetricEigen(cov, lambda, axes);
        glm::dmat3 metric(0.0);
        for (int e = 0; e < 3; ++e) {
            const double l = std::max(lambda[e], 1e-12 * lambda.z);  // near-flat tets
            metric += glm::outerProduct(axes[e], axes[e]) / (3.0 * l * (1.0 + 2e-6));
        }
        t.balls.positions.push_back(centre);
        t.balls.radii.push_back(radius * (1.0 + 1e-6));
        t.balls.metrics.push_back(metric);
        t.balls.values.push_back(0.0f);
    }
    t.vertexGradients.resize(n);
    for (size_t i = 0; i < n; ++i) t.vertexGradients[i] = weight[i] > 0.0 ? sum[i] / weight[i] : dvec3(0.0);
    t.balls.unit = 1.0;
    OctreeParams params;
    params.leafSamples = 16;
    t.octree = RedundantOctree::build(t.balls, params);
    return t;
}

FieldSample TetLinear::evaluate(const dvec3& x) const {
    FieldSample out;
    double best = -std::numeric_limits<double>::max();
    uint32_t bestTet = UINT32_MAX;
    dvec4 bestL(0.0);
    octree.forEachCandidate(x, [&](uint32_t i) {
        const Tet& t = mesh->tets[i];
        const dvec4 l = barycentric(mesh->points[t[0]], mesh->points[t[1]], mesh->points[t[2]],
                                    mesh->points[t[3]], x);
        const double m = std::min(std::min(l.x, l.y), std::min(l.z, l.w));
        if (m > best) {
            best = m;
            bestTet = i;
            bestL = l;
        }
    });
    if (bestTet == UINT32_MAX) {
        out.fallback = true;
        return out;
    }
    const Tet& t = mesh->tets[bestTet];
    for (int k = 0; k < 4; ++k) {
        out.value += bestL[k] * mesh->values[t[size_t(k)]];
        out.gradient += bestL[k] * vertexGradients[t[size_t(k)]];
    }
    out.fallback = best < -1e-4;  // the GPU (float) uses the same threshold
    return out;
}

}  // namespace vmls
