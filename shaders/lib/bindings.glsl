// Declarations shared by the entry points: parameters, volume samples and specialization constants.
#ifndef VMLS_BINDINGS_GLSL
#define VMLS_BINDINGS_GLSL

#include "shared/raycast_layout.h"

layout(local_size_x_id = VMLS_SC_WORKGROUP_X, local_size_y_id = VMLS_SC_WORKGROUP_Y) in;
layout(constant_id = VMLS_SC_BASIS) const int kBasis = 1;
layout(constant_id = VMLS_SC_GRADIENT) const int kGradient = 0;
layout(constant_id = VMLS_SC_LIGHTING) const int kLighting = 0;
layout(constant_id = VMLS_SC_METHOD) const int kMethod = 0;
layout(constant_id = VMLS_SC_WEIGHT) const int kWeight = 0;
layout(constant_id = VMLS_SC_NEIGHBOURS) const int kNeighbours = 0;
layout(constant_id = VMLS_SC_DOMAIN) const int kDomain = 0;
layout(constant_id = VMLS_SC_SUPPORT) const int kSupport = 0;
layout(constant_id = VMLS_SC_PIVOT) const float kPivot = float(VMLS_PIVOT_RELATIVE);

layout(std140, set = 0, binding = VMLS_BINDING_PARAMS) uniform Params { RenderParams params; };
layout(set = 0, binding = VMLS_BINDING_VOLUME) uniform samplerBuffer volumeSamples;
layout(set = 0, binding = VMLS_BINDING_POINTS) uniform samplerBuffer pointSamples;
layout(set = 0, binding = VMLS_BINDING_POINT_RADII) uniform samplerBuffer pointRadii;
layout(set = 0, binding = VMLS_BINDING_POINT_METRICS) uniform samplerBuffer pointMetrics;
layout(set = 0, binding = VMLS_BINDING_OCTREE_NODES) uniform usamplerBuffer octreeNodes;
layout(set = 0, binding = VMLS_BINDING_OCTREE_REFS) uniform usamplerBuffer octreeRefs;
layout(set = 0, binding = VMLS_BINDING_TETS) uniform usamplerBuffer tetIndices;
layout(set = 0, binding = VMLS_BINDING_VERTEX_GRADIENTS) uniform samplerBuffer vertexGradients;

#endif
