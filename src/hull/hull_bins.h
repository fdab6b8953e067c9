// The triangles of a hull by screen tile, for one pinhole camera: each ray of a tile then tests
// the tile's short list, in the order the BVH walk would meet them, instead of walking the BVH
// (all rays of a workgroup read the same list). The GPU layout is shaders/shared/hull_layout.h's
// (VMLS_BINDING_HULL_BINS); the renderer bins every view on the host (src/render/hull_gpu.cpp).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "base/camera.h"
#include "core/math.h"

namespace vmls {

struct HullTileBins {
    uint32_t tilesX = 0, tilesY = 0;  // tiles of VMLS_HULL_BIN_TILE pixels per side
    std::vector<uint32_t> texels;     // per tile (first, count), then the lists
    // The pixels of the tiles that hold a list or walk: [x0, x1) x [y0, y1); empty when no ray
    // can cross the surface.
    uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    size_t listed = 0;    // list entries over all tiles
    uint32_t walked = 0;  // tiles whose rays walk the BVH (count VMLS_HULL_BIN_WALK)
};

/// Bins `triangles` (VMLS_HULL_TRIANGLE_TEXELS texels per triangle in leaf order, as
/// HullGpuData::triangles, in the coordinates of camera.eye) by the tiles of `camera`'s image.
/// A tile lists every triangle whose projection, grown by the float error of the GPU's rays and
/// vertices (at least 1/20 pixel), reaches one of its pixel centres: a superset of the triangles
/// its rays cross, for rays from the eye at t >= 0. A triangle reaching the eye's plane is listed
/// everywhere, one wholly behind the eye nowhere. A tile of more than `cap` triangles gets
/// VMLS_HULL_BIN_WALK instead of its list.
HullTileBins binHullTriangles(std::span<const vec4> triangles, const CameraBasis& camera,
                              uint32_t cap);

}  // namespace vmls
