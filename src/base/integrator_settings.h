// What the integrators take, on the CPU and the GPU: the scene's [integration] and [lighting]
// sections with what follows from the volume.
#pragma once

#include "base/integration_params.h"
#include "base/lighting_params.h"
#include "core/math.h"

namespace vmls {

struct IntegratorSettings {
    IntegrationParams integration;
    LightingParams lighting;            // disabled: the unshaded integral
    double gradientFloor = 0.0;         // |grad f| (per world unit) below which the normal is
                                        // undefined (shaded as if facing the light)
    bool preintegratedLighting = true;  // false: one normal per interval (its back end), which
                                        // a study compares with

    /// The settings of a scene's sections over a volume whose transfer range is `range` and whose
    /// length unit is `unit` world units: gradientFloor = 1e-6 x (range width) per length unit.
    static IntegratorSettings of(const IntegrationParams& integration,
                                 const LightingParams& lighting, dvec2 range, double unit) {
        return {integration, lighting, 1e-6 * (range.y - range.x) / unit, true};
    }
};

}  // namespace vmls
