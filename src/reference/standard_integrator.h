// CPU reference of the standard (constant-step) preintegrated scheme (Sec. 4.1, 5).
#pragma once

#include <cstdint>

#include "core/math.h"
#include "preint/preint_table.h"
#include "reference/lighting.h"
#include "reference/field.h"
#include "reference/mls_reference.h"
#include "skip/value_ranges.h"

namespace vmls {

/// Shading factors of an interval from those at its ends: interpolated along it (preintegrated
/// lighting), or the back end's for both without preintegration (one normal per interval).
inline ShadeEnds intervalShading(const IntegratorSettings& settings, dvec2 front, dvec2 back) {
    if (!settings.preintegratedLighting) front = back;
    return {front.x, back.x, front.y, back.y};
}

/// What one ray accumulated.
struct RayResult {
    dvec4 color{0.0};  // premultiplied rgb, alpha
    uint64_t evaluations = 0;
    uint64_t fallbacks = 0;
};

/// Integrates one ray through each span of the field's domain: samples at k*step (units) from the eye, clipped first
/// and last intervals through PreintTables::lookupLength, front-to-back compositing (Eq. 14, 15).
/// The step is settings.integration.standardStep(); tables.lengths must be standardLengths of it.
/// `dir` is normalized. With lighting enabled the tables must be weighted (front/back parts, Lum
/// et al.). With `skip`, a ray in a transparent stretch of macrocells moves to the last sample
/// inside it (as shaders/raycast_standard.comp), which changes no image.
RayResult integrateStandard(const Field& field, const PreintTables& tables,
                            const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir,
                            const SkipMask* skip = nullptr);

}  // namespace vmls
