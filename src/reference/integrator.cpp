// Scheme dispatch for the CPU reference.
#include "reference/integrator.h"

namespace vmls {

RayResult integrateRay(const Field& field, const PreintTables& tables,
                       const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir,
                       const SkipMask* skip) {
    if (settings.integration.scheme == Scheme::Adaptive)
        return settings.integration.subdivision == Subdivision::Predicted
                   ? integratePredicted(field, tables, settings, eye, dir, skip)
                   : integrateAdaptive(field, tables, settings, eye, dir, skip);
    return integrateStandard(field, tables, settings, eye, dir, skip);
}

RayResult integrateRay(const RegularGrid& grid, const ReconstructionParams& mls,
                       const PreintTables& tables, const IntegratorSettings& settings,
                       const dvec3& eye, const dvec3& dir) {
    return integrateRay(gridField(grid, mls), tables, settings, eye, dir);
}

}  // namespace vmls
