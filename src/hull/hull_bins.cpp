// Per-view binning of the hull's triangles by screen tile (see hull_bins.h).
#include "hull/hull_bins.h"

#include <algorithm>
#include <cmath>

#include "shared/hull_layout.h"

namespace vmls {
namespace {

// Pixel-centre coordinates of a direction in camera space (x right, y up, z forward, z > 0):
// pixel (i, j) of CameraBasis::rayDirection sits at (i, j).
dvec2 pixelOf(const CameraBasis& c, const dvec3& p) {
    const double sx = p.x / p.z, sy = p.y / p.z;
    return {(sx / (c.tanHalfFov * c.aspect) + 1.0) * 0.5 * c.width - 0.5,
            (1.0 - sy / c.tanHalfFov) * 0.5 * c.height - 0.5};
}

}  // namespace

HullTileBins binHullTriangles(std::span<const vec4> triangles, const CameraBasis& camera,
                              uint32_t cap) {
    constexpr uint32_t T = VMLS_HULL_BIN_TILE;
    HullTileBins bins;
    bins.tilesX = (camera.width + T - 1) / T;
    bins.tilesY = (camera.height + T - 1) / T;
    const size_t tiles = size_t(bins.tilesX) * bins.tilesY;
    const size_t n = triangles.size() / VMLS_HULL_TRIANGLE_TEXELS;
    // Each triangle's rectangle of tiles, [x0, x1) x [y0, y1) (x0 == x1: none).
    std::vector<glm::uvec4> rects(n);
    std::vector<uint32_t> counts(tiles, 0);
    // Within this fraction of a vertex's distance from the eye's plane, it counts as on it.
    constexpr double kPlane = 1e-6;
    // The GPU's crossings are those of float rays with float vertices (relative to the hull's
    // origin, as camera.eye is): a vertex's direction from the eye is known there to about
    // kRel (|eye| + |v|) / |v - eye| radians, the ray's own to about kRel; 1e-6 is several times
    // float's rounding. Grown by that in pixels (and a twentieth of a pixel more), a projection
    // reaches every pixel whose float ray can cross the triangle.
    constexpr double kRel = 1e-6, kPixels = 0.05;
    const double pixelsPerTan = 0.5 * camera.height / camera.tanHalfFov;
    const double eyeNorm = glm::length(camera.eye);
    const double w = camera.width, h = camera.height;
    for (size_t k = 0; k < n; ++k) {
        dvec3 q[3];
        bool behind = true, onPlane = false;  // q: camera space (x right, y up, z forward)
        for (int v = 0; v < 3; ++v) {
            const dvec3 p = dvec3(vec3(triangles[VMLS_HULL_TRIANGLE_TEXELS * k + v])) - camera.eye;
            q[v] = dvec3(glm::dot(p, camera.right), glm::dot(p, camera.up),
                         glm::dot(p, camera.forward));
            const double eps = kPlane * glm::length(p);
            behind = behind && q[v].z < -eps;
            onPlane = onPlane || !(q[v].z > eps);
        }
        glm::uvec4 r(0u);
        if (behind) {
            // No ray from the eye at t >= 0 reaches it.
        } else if (onPlane) {
            r = glm::uvec4(0u, 0u, bins.tilesX, bins.tilesY);
        } else {
            // The projection is the triangle of the projected vertices.
            dvec2 lo(1e300), hi(-1e300);
            double margin = kPixels;
            for (int v = 0; v < 3; ++v) {
                const dvec3& p = q[v];
                const dvec2 s = pixelOf(camera, p);
                lo = glm::min(lo, s);
                hi = glm::max(hi, s);
                // Pixels per radian there: d(tan)/d(angle) = 1 + tan^2 along each axis.
                const double tx = p.x / p.z, ty = p.y / p.z;
                const double vNorm = glm::length(dvec3(vec3(triangles[VMLS_HULL_TRIANGLE_TEXELS * k + v])));
                const double angle = kRel * (1.0 + (eyeNorm + vNorm) / glm::length(p));
                margin = std::max(margin, kPixels + angle * pixelsPerTan * (1.0 + tx * tx + ty * ty));
            }
            lo -= margin;
            hi += margin;
            // Pixel centres i with lo <= i <= hi, clamped to the image (NaN-safe: a NaN vertex
            // fails every comparison and bins nowhere).
            if (hi.x >= 0.0 && hi.y >= 0.0 && lo.x <= w - 1.0 && lo.y <= h - 1.0) {
                const uint32_t i0 = uint32_t(std::ceil(std::max(lo.x, 0.0)));
                const uint32_t j0 = uint32_t(std::ceil(std::max(lo.y, 0.0)));
                const uint32_t i1 = uint32_t(std::floor(std::min(hi.x, w - 1.0)));
                const uint32_t j1 = uint32_t(std::floor(std::min(hi.y, h - 1.0)));
                if (i0 <= i1 && j0 <= j1) r = glm::uvec4(i0 / T, j0 / T, i1 / T + 1, j1 / T + 1);
            }
        }
        rects[k] = r;
        for (uint32_t ty = r.y; ty < r.w; ++ty)
            for (uint32_t tx = r.x; tx < r.z; ++tx) counts[size_t(ty) * bins.tilesX + tx]++;
    }
    // Offsets of the lists (past the tile texels), the long ones walked.
    bins.texels.assign(2 * tiles, 0u);
    size_t next = 2 * tiles;
    uint32_t tx0 = bins.tilesX, ty0 = bins.tilesY, tx1 = 0, ty1 = 0;
    for (size_t t = 0; t < tiles; ++t) {
        const uint32_t c = counts[t];
        if (c == 0) continue;
        const uint32_t tx = uint32_t(t % bins.tilesX), ty = uint32_t(t / bins.tilesX);
        tx0 = std::min(tx0, tx), ty0 = std::min(ty0, ty);
        tx1 = std::max(tx1, tx + 1), ty1 = std::max(ty1, ty + 1);
        if (c > cap) {
            bins.texels[2 * t + 1] = VMLS_HULL_BIN_WALK;
            bins.walked++;
            counts[t] = 0;
            continue;
        }
        bins.texels[2 * t] = uint32_t(next);
        next += c;
        bins.listed += c;
    }
    if (tx0 < tx1) {
        bins.x0 = tx0 * T, bins.y0 = ty0 * T;
        bins.x1 = std::min(tx1 * T, camera.width), bins.y1 = std::min(ty1 * T, camera.height);
    }
    // The lists, each in leaf order (triangles in ascending order).
    bins.texels.resize(next);
    for (size_t k = 0; k < n; ++k) {
        const glm::uvec4 r = rects[k];
        for (uint32_t ty = r.y; ty < r.w; ++ty)
            for (uint32_t tx = r.x; tx < r.z; ++tx) {
                const size_t t = size_t(ty) * bins.tilesX + tx;
                if (counts[t] == 0) continue;  // walked
                uint32_t& c = bins.texels[2 * t + 1];
                bins.texels[bins.texels[2 * t] + c++] = uint32_t(k);
            }
    }
    return bins;
}

}  // namespace vmls
