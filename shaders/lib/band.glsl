// The ray of an invocation of a ray-casting pass: the push constants (shared/raycast_layout.h
// BandPush) name the tile and the rectangle of it that the pass dispatches.
#ifndef VMLS_BAND_GLSL
#define VMLS_BAND_GLSL

layout(push_constant) uniform Band { BandPush band; };

// This invocation's pixel (image coordinates) and the index of its ray state within the tile;
// false outside the tile. A workgroup is 8 x 8 rays (src/render/renderer.cpp), each subgroup of
// 8 consecutive invocations (lavapipe's) a row of 8 of them. Over scattered samples a subgroup
// takes a 4 x 2 block instead: its samples lie closer together, so more of its lanes walk the
// same octree leaf (bucky_tets 1.08x); on grids rows are faster (bucky 0.91x, headsq 0.96x as
// blocks). Images are the same either way.
bool bandRay(out uvec2 pixel, out uint index) {
    uvec2 local = gl_GlobalInvocationID.xy;
    if (kNeighbours == VMLS_NEIGHBOURS_OCTREE) {
        uvec2 l = gl_LocalInvocationID.xy;  // x: the lane, y: the subgroup
        local = gl_WorkGroupID.xy * 8u +
                uvec2((l.y & 1u) * 4u + (l.x & 3u), (l.y >> 1u) * 2u + (l.x >> 2u));
    }
    local += band.rows.zw;  // column, row within the tile
    pixel = local + uvec2(0u, band.rows.x);
    index = local.y * params.image.x + local.x;
    return local.x < params.image.x && local.y < band.rows.y;
}

#endif
