// Regular grids: the Marschner-Lobb test function, sampled at the grid positions.
#include "volume/regular_grid.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "shared/marschner_lobb.h"

namespace vmls {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFm = VMLS_MARSCHNER_LOBB_FM;
constexpr double kAlpha = VMLS_MARSCHNER_LOBB_ALPHA;

}  // namespace

double marschnerLobb(const dvec3& p) {
    const double r = std::sqrt(p.x * p.x + p.y * p.y);
    const double rhoR = std::cos(2.0 * kPi * kFm * std::cos(kPi * r / 2.0));
    return (1.0 - std::sin(kPi * p.z / 2.0) + kAlpha * (1.0 + rhoR)) / (2.0 * (1.0 + kAlpha));
}

dvec3 marschnerLobbGradient(const dvec3& p) {
    const double scale = 1.0 / (2.0 * (1.0 + kAlpha));
    const double r = std::sqrt(p.x * p.x + p.y * p.y);
    // d rho_r / dr = sin(2 pi f_M cos(pi r/2)) * pi^2 f_M * sin(pi r/2); divided by r for x/r, y/r,
    // with the limit sin(pi r/2)/r -> pi/2 at the axis.
    const double sinOverR = r < 1e-12 ? kPi / 2.0 : std::sin(kPi * r / 2.0) / r;
    const double radial =
        std::sin(2.0 * kPi * kFm * std::cos(kPi * r / 2.0)) * kPi * kPi * kFm * sinOverR;
    return scale * dvec3(kAlpha * radial * p.x, kAlpha * radial * p.y,
                         -(kPi / 2.0) * std::cos(kPi * p.z / 2.0));
}

RegularGrid sampleMarschnerLobb(const uvec3& dims, const dvec3& origin, const dvec3& spacing) {
    return sampleGrid(dims, origin, spacing, [](const dvec3& p) { return marschnerLobb(p); });
}

void RegularGrid::checkFinite(const std::string& what) const {
    const std::span<const float> s = samples();
    for (size_t n = 0; n < s.size(); ++n) {
        if (std::isfinite(s[n])) continue;
        const size_t i = n % dims.x;
        const size_t j = (n / dims.x) % dims.y;
        const size_t k = n / (size_t(dims.x) * dims.y);
        fail(what, ": sample (i, j, k) = (", i, ", ", j, ", ", k, ") is ", double(s[n]),
             "; every sample must be finite (this is the first bad one)");
    }
}

void RegularGrid::updateValueRange() {
    const std::span<const float> s = samples();
    const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
    minValue = double(*lo);
    maxValue = double(*hi);
}

}  // namespace vmls
