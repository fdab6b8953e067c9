// Lets the layout headers in shaders/shared compile both as GLSL 460 and as C++20: on the C++ side
// GLSL's scalar, vector and matrix type names and bit-cast functions map to GLM, the structs and
// functions live in namespace vmls::shared, and VMLS_INLINE makes a function defined in a header
// `inline`.
#ifndef VMLS_SHARED_PRELUDE_H
#define VMLS_SHARED_PRELUDE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace vmls::shared {
using uint = uint32_t;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec2 = glm::uvec2;
using uvec3 = glm::uvec3;
using uvec4 = glm::uvec4;
using ivec3 = glm::ivec3;
using ivec4 = glm::ivec4;
using mat3 = glm::mat3;
using glm::floatBitsToUint;
using glm::uintBitsToFloat;
}  // namespace vmls::shared
#define VMLS_SHARED_BEGIN namespace vmls::shared {
#define VMLS_SHARED_END }
#define VMLS_ASSERT_SIZE(T, n) static_assert(sizeof(T) == (n), #T " must match its GLSL layout")
#define VMLS_INLINE inline
#else
#define VMLS_SHARED_BEGIN
#define VMLS_SHARED_END
#define VMLS_ASSERT_SIZE(T, n)
#define VMLS_INLINE
#endif

#endif
