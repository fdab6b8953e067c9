// The ray of an invocation of a ray-casting pass: the push constants (shared/raycast_layout.h
// BandPush) name the tile and the rectangle of it that the pass dispatches.
#ifndef VMLS_BAND_GLSL
#define VMLS_BAND_GLSL

layout(push_constant) uniform Band { BandPush band; };

// This invocation's pixel (image coordinates) and the index of its ray state within the tile;
// false outside the tile.
bool bandRay(out uvec2 pixel, out uint index) {
    uvec2 local = gl_GlobalInvocationID.xy + band.rows.zw;  // column, row within the tile
    pixel = local + uvec2(0u, band.rows.x);
    index = local.y * params.image.x + local.x;
    return local.x < params.image.x && local.y < band.rows.y;
}

#endif
