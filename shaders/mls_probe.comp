#version 460
// Test probe: MLS value and gradient at given world positions, compared with the CPU reference.
#extension GL_GOOGLE_include_directive : require

#include "lib/bindings.glsl"
#include "lib/reconstruct.glsl"

layout(std430, set = 0, binding = VMLS_BINDING_PROBE_IN) readonly buffer ProbeIn { vec4 points[]; };
layout(std430, set = 0, binding = VMLS_BINDING_PROBE_OUT) writeonly buffer ProbeOut { ProbeResult results[]; };

void main() {
    uint index = gl_GlobalInvocationID.x;
    if (index >= params.image.z) return;
    MlsResult m = reconstruct(points[index].xyz);
    results[index].valueGradient = vec4(m.value, m.gradient);
    results[index].flags = uvec4(m.fallback ? 1u : 0u, 0u, 0u, 0u);
}
