// Maps ShaderId to the SPIR-V arrays glslangValidator generated (--vn).
#include "shader_registry.h"

#include "shaders/hull_intervals_spv.h"
#include "shaders/mls_probe_spv.h"
#include "shaders/octree_probe_spv.h"
#include "shaders/raycast_adaptive_spv.h"
#include "shaders/raycast_predicted_spv.h"
#include "shaders/raycast_standard_spv.h"

namespace vmls {

std::span<const uint32_t> shaderSpirv(ShaderId id) {
    switch (id) {
        case ShaderId::RaycastStandard: return raycast_standard_spv;
        case ShaderId::RaycastAdaptive: return raycast_adaptive_spv;
        case ShaderId::RaycastPredicted: return raycast_predicted_spv;
        case ShaderId::MlsProbe: return mls_probe_spv;
        case ShaderId::OctreeProbe: return octree_probe_spv;
        case ShaderId::HullIntervals: return hull_intervals_spv;
    }
    return {};
}

}  // namespace vmls
