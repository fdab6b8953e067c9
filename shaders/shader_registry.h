// The SPIR-V of every compute entry point, embedded at build time.
#pragma once

#include <cstdint>
#include <span>

namespace vmls {

enum class ShaderId {
    RaycastStandard,
    RaycastAdaptive,
    RaycastPredicted,
    MlsProbe,
    OctreeProbe,
    HullIntervals
};

/// SPIR-V words of a shader.
std::span<const uint32_t> shaderSpirv(ShaderId id);

}  // namespace vmls
