// Lets the layout headers in shaders/shared compile both as GLSL 460 and as C++20: on the C++ side
// GLSL's scalar and vector type names map to GLM, and the structs live in namespace vmls::shared.
#ifndef VMLS_SHARED_PRELUDE_H
#define VMLS_SHARED_PRELUDE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace vmls::shared {
using uint = uint32_t;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using ivec4 = glm::ivec4;
}  // namespace vmls::shared
#define VMLS_SHARED_BEGIN namespace vmls::shared {
#define VMLS_SHARED_END }
#define VMLS_ASSERT_SIZE(T, n) static_assert(sizeof(T) == (n), #T " must match its GLSL layout")
#else
#define VMLS_SHARED_BEGIN
#define VMLS_SHARED_END
#define VMLS_ASSERT_SIZE(T, n)
#endif

#endif
