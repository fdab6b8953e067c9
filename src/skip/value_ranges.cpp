// Value ranges per macrocell, their classification by the tables, and the CPU leap.
#include "skip/value_ranges.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shared/raycast_layout.h"

namespace vmls {

glm::uvec3 macrocellDims(const Box& box, double edge, uint32_t maxPerAxis) {
    glm::uvec3 dims(1u);
    for (int a = 0; a < 3; ++a) {
        double n = std::ceil((box.hi[a] - box.lo[a]) / edge);
        dims[a] = uint32_t(std::clamp(std::isfinite(n) ? n : 1.0, 1.0, double(maxPerAxis)));
    }
    return dims;
}

glm::uvec3 ValueRangeGrid::cellOf(const dvec3& x) const {
    dvec3 p = (x - box.lo) / cellSize();
    glm::uvec3 c;
    for (int a = 0; a < 3; ++a)
        c[a] = uint32_t(std::clamp(std::floor(p[a]), 0.0, double(dims[a] - 1)));
    return c;
}

ValueRangeBuilder::ValueRangeBuilder(const Box& box, const glm::uvec3& dims) {
    m_grid.box = box;
    m_grid.dims = dims;
    m_grid.ranges.assign(size_t(dims.x) * dims.y * dims.z,
                         vec2(std::numeric_limits<float>::max(), -std::numeric_limits<float>::max()));
    m_cellSize = m_grid.cellSize();
    m_pad = 0.01 * m_cellSize;
}

void ValueRangeBuilder::add(const dvec3& lo, const dvec3& hi, float f) {
    glm::uvec3 c0, c1;
    for (int a = 0; a < 3; ++a) {
        double p0 = std::floor((lo[a] - m_pad[a] - m_grid.box.lo[a]) / m_cellSize[a]);
        double p1 = std::floor((hi[a] + m_pad[a] - m_grid.box.lo[a]) / m_cellSize[a]);
        double last = double(m_grid.dims[a] - 1);
        if (p1 < 0.0 || p0 > last) return;
        c0[a] = uint32_t(std::max(p0, 0.0));
        c1[a] = uint32_t(std::min(p1, last));
    }
    for (uint32_t z = c0.z; z <= c1.z; ++z)
        for (uint32_t y = c0.y; y <= c1.y; ++y) {
            vec2* row = &m_grid.ranges[m_grid.index(glm::uvec3(0u, y, z))];
            for (uint32_t x = c0.x; x <= c1.x; ++x) {
                row[x].x = std::min(row[x].x, f);
                row[x].y = std::max(row[x].y, f);
            }
        }
}

void ValueRangeBuilder::addZero(const glm::uvec3& c) {
    vec2& r = m_grid.ranges[m_grid.index(c)];
    r.x = std::min(r.x, 0.0f);
    r.y = std::max(r.y, 0.0f);
}

ValueRangeGrid ValueRangeBuilder::finish(double overshoot, double margin) {
    m_grid.overshoot = overshoot;
    for (vec2& r : m_grid.ranges) {
        if (r.x > r.y) continue;
        double c = 0.5 * (double(r.x) + double(r.y));
        double h = 0.5 * (double(r.y) - double(r.x)) + margin / std::max(overshoot, 1.0);
        // Outward rounding: a float range that holds the double one.
        r = vec2(std::nextafter(float(c - overshoot * h), -std::numeric_limits<float>::max()),
                 std::nextafter(float(c + overshoot * h), std::numeric_limits<float>::max()));
    }
    return std::move(m_grid);
}

SkipMask classifyRanges(const ValueRangeGrid& ranges, const PreintTables& tables) {
    SkipMask mask;
    mask.box = ranges.box;
    mask.dims = ranges.dims;
    mask.transparent.assign(ranges.ranges.size(), 0u);
    const uint32_t n = tables.size;
    if (n < 2 || tables.levels() == 0) return mask;
    // opaqueBelow[k] = pairs of neighbouring nodes (i, i + 1) with i < k whose entries are not
    // zero at some level (either order of the ends).
    std::vector<uint32_t> opaqueBelow(n, 0u);
    for (uint32_t i = 0; i + 1 < n; ++i) {
        bool opaque = false;
        for (uint32_t level = 0; level < tables.levels() && !opaque; ++level)
            for (uint32_t o = 0; o < 2 && !opaque; ++o) {
                uint32_t f = i + o, b = i + 1 - o;
                if (tables.weighted) {
                    const vec4& front = tables.texelWeighted(level, f, b, 0);
                    const vec4& back = tables.texelWeighted(level, f, b, 1);
                    opaque = front != vec4(0.0f) || back != vec4(0.0f);
                } else {
                    opaque = tables.texel(level, f, b) != vec4(0.0f);
                }
            }
        opaqueBelow[i + 1] = opaqueBelow[i] + (opaque ? 1u : 0u);
    }
    const double scale = double(n - 1) / (tables.range.y - tables.range.x);
    auto node = [&](double s) {
        double x = std::clamp((s - tables.range.x) * scale, 0.0, double(n - 1));
        return std::min(uint32_t(std::floor(x)), n - 2);
    };
    size_t count = 0;
    for (size_t c = 0; c < ranges.ranges.size(); ++c) {
        vec2 r = ranges.ranges[c];
        if (r.x > r.y) r = vec2(0.0f);
        if (!(std::isfinite(r.x) && std::isfinite(r.y))) continue;
        uint32_t i0 = node(r.x), i1 = node(r.y) + 1;  // nodes i0 .. i1
        if (opaqueBelow[i1] == opaqueBelow[i0]) {
            mask.transparent[c] = 1u;
            ++count;
        }
    }
    mask.transparentShare = ranges.ranges.empty() ? 0.0 : double(count) / double(ranges.ranges.size());
    return mask;
}

double transparentRunEnd(const SkipMask& mask, const dvec3& eye, const dvec3& dir, double t,
                         double tLimit) {
    const dvec3 cell = (mask.box.hi - mask.box.lo) / dvec3(mask.dims);
    const dvec3 p = (eye + t * dir - mask.box.lo) / cell;
    ivec3 c;
    for (int a = 0; a < 3; ++a)
        c[a] = int(std::clamp(std::floor(p[a]), 0.0, double(mask.dims[a] - 1)));
    auto transparent = [&](const ivec3& q) {
        return mask.transparent[size_t(q.x) + size_t(mask.dims.x) * (size_t(q.y) + size_t(mask.dims.y) * q.z)] != 0u;
    };
    if (!transparent(c)) return t;
    dvec3 tMax, tDelta;
    ivec3 step;
    for (int a = 0; a < 3; ++a) {
        step[a] = dir[a] > 0.0 ? 1 : dir[a] < 0.0 ? -1 : 0;
        if (step[a] == 0) {
            tMax[a] = std::numeric_limits<double>::infinity();
            tDelta[a] = 0.0;
            continue;
        }
        double boundary = mask.box.lo[a] + double(c[a] + (step[a] > 0 ? 1 : 0)) * cell[a];
        tMax[a] = (boundary - eye[a]) / dir[a];
        tDelta[a] = cell[a] / std::abs(dir[a]);
    }
    double tEnd = t;
    for (uint32_t i = 0; i < VMLS_SKIP_MAX_CELLS; ++i) {
        int a = tMax.x <= tMax.y && tMax.x <= tMax.z ? 0 : tMax.y <= tMax.z ? 1 : 2;
        tEnd = std::max(tMax[a], t);
        if (tEnd >= tLimit) return tLimit;
        c[a] += step[a];
        if (c[a] < 0 || c[a] >= int(mask.dims[a])) return tEnd;
        tMax[a] += tDelta[a];
        if (!transparent(c)) return tEnd;
    }
    return tEnd;
}

double skipWholeIntervals(const SkipMask& mask, const dvec3& eye, const dvec3& dir, double t0,
                          double tLimit, double period) {
    const double tb = transparentRunEnd(mask, eye, dir, t0, tLimit);
    if (tb >= tLimit) return tLimit;
    return t0 + std::floor((tb - t0) / period) * period;
}

}  // namespace vmls
