// A vector as messages print it: "[x, y, z]".
#pragma once

#include <cstddef>
#include <string>

#include "core/error.h"
#include "core/math.h"

namespace vmls {

/// n numbers as "[a, b, ...]" (cat's precision).
inline std::string formatVec(const double* v, size_t n) {
    std::string s = "[";
    for (size_t i = 0; i < n; ++i) s += cat(i ? ", " : "", v[i]);
    return s + "]";
}
inline std::string formatVec(const dvec3& v) { return formatVec(&v.x, 3); }

}  // namespace vmls
