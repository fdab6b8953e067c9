// NaN-safe error measures for the tests: the worst of many errors is non-finite as soon as one
// error is, so `EXPECT_LE(worst.value(), tol)` fails where `std::max(worst, NaN)` would pass.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <vector>

#include "core/math.h"

namespace vmls::testing {

/// The largest of the errors added; NaN once any added error is NaN, +inf once one is infinite
/// (and none is NaN). Empty: 0. `std::max(worst, e)` drops a NaN `e`; this never does.
class WorstError {
public:
    /// Adds one error; returns true when it is the one value() now reports (the first NaN, the
    /// first infinity, or a larger finite error), so a caller can note where the worst was.
    bool add(double error) {
        ++m_count;
        if (std::isnan(error)) {
            ++m_nonFinite;
            if (std::isnan(m_worst)) return false;
            m_worst = error;
            return true;
        }
        if (std::isinf(error)) {
            ++m_nonFinite;
            if (!std::isfinite(m_worst)) return false;
            m_worst = std::numeric_limits<double>::infinity();
            return true;
        }
        if (!std::isfinite(m_worst) || !(error > m_worst)) return false;
        m_worst = error;
        return true;
    }
    /// The worst error (see the class): compare it with a tolerance, print it.
    double value() const { return m_worst; }
    /// How many errors were added, and how many of them were NaN or infinite.
    size_t count() const { return m_count; }
    size_t nonFinite() const { return m_nonFinite; }

private:
    double m_worst = 0.0;
    size_t m_count = 0, m_nonFinite = 0;
};

/// The worst of a few errors as WorstError ranks them (`std::max` of two passes over a NaN second).
inline double worstOf(std::initializer_list<double> errors) {
    WorstError worst;
    for (double e : errors) worst.add(e);
    return worst.value();
}

/// The index of the worst of `errors` as WorstError ranks them: the first NaN, else the first
/// infinity, else the first largest; 0 when empty. (`std::max_element` passes over a NaN.)
inline size_t worstIndex(const std::vector<double>& errors) {
    WorstError worst;
    size_t at = 0;
    for (size_t i = 0; i < errors.size(); ++i)
        if (worst.add(errors[i])) at = i;
    return at;
}

/// |got - want| / max(|want|, floor): relative error, with a floor where `want` may vanish (0: a
/// plain relative error). NaN when either is NaN (the difference is).
inline double relativeError(double got, double want, double floor = 0.0) {
    return std::abs(got - want) / std::max(std::abs(want), floor);
}

/// |got - want| / max(|want|, floor) for vectors (Euclidean lengths), as the scalar one.
inline double relativeError(const dvec3& got, const dvec3& want, double floor = 0.0) {
    return glm::length(got - want) / std::max(glm::length(want), floor);
}

/// The largest componentwise |a - b|; NaN or +inf when a component is.
inline double maxAbsDiff(const dvec4& a, const dvec4& b) {
    const dvec4 d = glm::abs(a - b);
    return worstOf({d.x, d.y, d.z, d.w});
}

}  // namespace vmls::testing
