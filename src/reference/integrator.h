// One entry point for the integration schemes of a scene (standard, adaptive, truth), shared by the
// CPU reference renderer and the GPU renderer's set-up.
#pragma once

#include <vector>

#include "io/scene.h"
#include "reference/adaptive_integrator.h"
#include "reference/standard_integrator.h"

namespace vmls {

/// The scheme with its parameters; Truth runs the standard scheme at step truthStep.
struct IntegratorSettings {
    Scheme scheme = Scheme::Standard;
    StandardSettings standard;  // standard and truth (step = truth step)
    AdaptiveSettings adaptive;
    Lighting lighting;          // shading of both schemes (disabled: the unshaded integral)
};

/// Settings from a scene's [integration] table (lighting stays disabled; see makeLighting).
IntegratorSettings integratorSettings(const IntegrationDesc& desc);

/// The preintegration lengths the scheme can use (and nothing more).
std::vector<double> tableLengths(const IntegratorSettings& settings);

/// Integrates one ray through the field with the scheme.
RayResult integrateRay(const Field& field, const PreintTables& tables,
                       const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir);

/// The same through a regular grid's box.
RayResult integrateRay(const RegularGrid& grid, const ReconstructionParams& mls,
                       const PreintTables& tables, const IntegratorSettings& settings,
                       const dvec3& eye, const dvec3& dir);

}  // namespace vmls
