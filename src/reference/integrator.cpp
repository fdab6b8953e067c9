// Scheme dispatch for the CPU reference.
#include "reference/integrator.h"

namespace vmls {

IntegratorSettings integratorSettings(const IntegrationDesc& desc) {
    IntegratorSettings s;
    s.scheme = desc.scheme;
    s.standard.step = desc.scheme == Scheme::Truth ? desc.truthStep : desc.step;
    s.standard.opacityCutoff = desc.opacityCutoff;
    s.adaptive.lMin = desc.lMin;
    s.adaptive.lMax = desc.lMax;
    s.adaptive.epsilon = desc.epsilon;
    s.adaptive.opacityCutoff = desc.opacityCutoff;
    s.adaptive.extrema = desc.extrema;
    return s;
}

std::vector<double> tableLengths(const IntegratorSettings& settings) {
    if (settings.scheme == Scheme::Adaptive)
        return adaptiveLengths(settings.adaptive.lMax, settings.adaptive.lMin);
    return standardLengths(settings.standard.step);
}

RayResult integrateRay(const Field& field, const PreintTables& tables,
                       const IntegratorSettings& settings, const dvec3& eye, const dvec3& dir) {
    if (settings.scheme == Scheme::Adaptive)
        return integrateAdaptive(field, tables, settings.adaptive, settings.lighting, eye, dir);
    return integrateStandard(field, tables, settings.standard, settings.lighting, eye, dir);
}

RayResult integrateRay(const RegularGrid& grid, const ReconstructionParams& mls,
                       const PreintTables& tables, const IntegratorSettings& settings,
                       const dvec3& eye, const dvec3& dir) {
    return integrateRay(gridField(grid, mls), tables, settings, eye, dir);
}

}  // namespace vmls
