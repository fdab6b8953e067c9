// Declarations shared by the entry points: parameters, volume samples and specialization constants.
#ifndef VMLS_BINDINGS_GLSL
#define VMLS_BINDINGS_GLSL

#include "shared/options.h"
#include "shared/raycast_layout.h"

layout(local_size_x_id = VMLS_SC_WORKGROUP_X, local_size_y_id = VMLS_SC_WORKGROUP_Y) in;
layout(constant_id = VMLS_SC_BASIS) const int kBasis = VMLS_BASIS_LINEAR;
layout(constant_id = VMLS_SC_GRADIENT) const int kGradient = VMLS_GRADIENT_APPROXIMATE;
layout(constant_id = VMLS_SC_LIGHTING) const int kLighting = VMLS_LIGHTING_OFF;
layout(constant_id = VMLS_SC_METHOD) const int kMethod = VMLS_METHOD_MLS;
layout(constant_id = VMLS_SC_WEIGHT) const int kWeight = VMLS_WEIGHT_WENDLAND;
layout(constant_id = VMLS_SC_NEIGHBOURS) const int kNeighbours = VMLS_NEIGHBOURS_GRID;
layout(constant_id = VMLS_SC_DOMAIN) const int kDomain = VMLS_DOMAIN_BOX;
layout(constant_id = VMLS_SC_SUPPORT) const int kSupport = VMLS_SUPPORT_BALL;
layout(constant_id = VMLS_SC_PIVOT) const float kPivot = float(VMLS_PIVOT_RELATIVE);
layout(constant_id = VMLS_SC_SKIP) const int kSkip = 0;
layout(constant_id = VMLS_SC_VOLUME_SHIFT) const int kVolumeShift = 0;

layout(std140, set = 0, binding = VMLS_BINDING_PARAMS) uniform Params { RenderParams params; };
// The same buffer, for the camera's fields: values read from a uniform buffer are inlined by
// lavapipe, which would compile the shader again for every view (see RenderParams).
layout(std430, set = 0, binding = VMLS_BINDING_VIEW) readonly buffer View {
    RenderParams viewParams;
};
layout(set = 0, binding = VMLS_BINDING_VOLUME) uniform samplerBuffer volumeSamples;
layout(set = 0, binding = VMLS_BINDING_VOLUME_PART) uniform samplerBuffer volumePart1;
layout(set = 0, binding = VMLS_BINDING_VOLUME_PART + 1) uniform samplerBuffer volumePart2;
layout(set = 0, binding = VMLS_BINDING_VOLUME_PART + 2) uniform samplerBuffer volumePart3;
layout(set = 0, binding = VMLS_BINDING_POINTS) uniform samplerBuffer pointSamples;
layout(set = 0, binding = VMLS_BINDING_POINT_BALLS) uniform samplerBuffer pointBalls;
layout(set = 0, binding = VMLS_BINDING_POINT_METRICS) uniform samplerBuffer pointMetrics;
layout(set = 0, binding = VMLS_BINDING_OCTREE_NODES) uniform usamplerBuffer octreeNodes;
layout(set = 0, binding = VMLS_BINDING_OCTREE_REFS) uniform usamplerBuffer octreeRefs;
layout(set = 0, binding = VMLS_BINDING_TETS) uniform usamplerBuffer tetIndices;
layout(set = 0, binding = VMLS_BINDING_VERTEX_GRADIENTS) uniform samplerBuffer vertexGradients;

// Sample i (index x + nx (y + ny z)) of the regular grid, from its part when it is split.
float volumeSample(int i) {
    if (kVolumeShift == 0) return texelFetch(volumeSamples, i).r;
    int part = i >> kVolumeShift;
    int j = i & ((1 << kVolumeShift) - 1);
    if (part == 0) return texelFetch(volumeSamples, j).r;
    if (part == 1) return texelFetch(volumePart1, j).r;
    if (part == 2) return texelFetch(volumePart2, j).r;
    return texelFetch(volumePart3, j).r;
}

#endif
