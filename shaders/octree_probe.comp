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
    uint offset, count;
    octreeLeaf(x, offset, count);
    uint base = index * uint(VMLS_OCTREE_PROBE_STRIDE);
    uint found = 0u;
    for (uint k = 0u; k < count; ++k) {
        uint i = texelFetch(octreeRefs, int(offset + k)).r;
        vec4 s = texelFetch(pointSamples, int(i));
        vec3 md;
        if (supportQ(int(i), s.xyz - x, md) >= 1.0) continue;
        if (found + 1u < uint(VMLS_OCTREE_PROBE_STRIDE)) words[base + 1u + found] = i;
        found += 1u;
    }
    words[base] = found;
}
