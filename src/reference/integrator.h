// One entry point for the integration schemes of a scene (standard, adaptive, truth) on the CPU.
#pragma once

#include "base/integrator_settings.h"
#include "reference/adaptive_integrator.h"
#include "reference/predicted_integrator.h"
#include "reference/standard_integrator.h"

namespace vmls {

/// Integrates one ray through the field with settings.integration's scheme (truth: the standard
/// scheme at truth_step).
/// `skip`: the transparent macrocells of empty-space skipping, or none.
RayResult integrateRay(const Field& field, const PreintTables& tables,
                       const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir,
                       const SkipMask* skip = nullptr);

/// The same through a regular grid's box.
RayResult integrateRay(const RegularGrid& grid, const ReconstructionParams& mls,
                       const PreintTables& tables, const IntegratorSettings& settings,
                       const dvec3& eye, const dvec3& dir);

}  // namespace vmls
