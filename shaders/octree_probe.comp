#version 460
// Test probe of the redundant octree: for each point, the samples whose support holds it, found
// the way the MLS walk finds them (the leaf's list filtered by distance), compared with brute
// force on the host.
#extension GL_GOOGLE_include_directive : require

#include "lib/bindings.glsl"
#include "lib/reconstruct.glsl"

layout(std430, set = 0, binding = VMLS_BINDING_PROBE_IN) readonly buffer ProbeIn { vec4 points[]; };
layout(std430, set = 0, binding = VMLS_BINDING_OCTREE_OUT) writeonly buffer ProbeOut { uint words[]; };

void main() {
    uint index = gl_GlobalInvocationID.x;
    if (index >= params.image.z) return;
    vec3 x = points[index].xyz;
    OctreeCursor cursor = octreeCursor(x);
    uint base = index * uint(VMLS_OCTREE_PROBE_STRIDE);
    uint found = 0u;
    uint i;
    while (octreeNext(cursor, i)) {
        if (i == kOctreeNone) continue;
        vec3 dw, md;
        if (supportQ(int(i), x, dw, md) >= 1.0) continue;
        if (found + 1u < uint(VMLS_OCTREE_PROBE_STRIDE)) words[base + 1u + found] = i;
        found += 1u;
    }
    words[base] = found;
}
