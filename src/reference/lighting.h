// Two-sided Blinn-Phong shading factors at a point of a ray (scenes/README.md [lighting]): the
// diffuse factor k_d multiplies the transfer function's colour, the specular k_s adds white. The
// integrators interpolate both linearly along an interval (preintegrated lighting, Lum et al. 2004).
#pragma once

#include "base/integrator_settings.h"
#include "core/math.h"

namespace vmls {

/// Shading factors (k_d, k_s) at a point with gradient `gradient` (world units) on a ray of unit
/// direction `dir`, with settings.lighting. Unlit: (1, 0). A gradient below
/// settings.gradientFloor: (ambient + diffuse, 0).
dvec2 shadeFactors(const IntegratorSettings& settings, const dvec3& gradient, const dvec3& dir);

}  // namespace vmls
