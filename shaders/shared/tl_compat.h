// tl_compat.h: lets one header compile as C++ (with GLM) and as GLSL 4.50.
// Included first by every header under shaders/shared/. Keep to the common subset:
// vec/mat/ivec/uvec types, dot/min/max/clamp/sqrt/abs/floor/ceil, no references,
// no templates, no GLSL-only qualifiers outside these macros (TL_PRECISE: GLSL's precise, which
// forbids fused multiply-adds, so a value computed on both sides is the same bit for bit).
#ifndef TL_COMPAT_H
#define TL_COMPAT_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace tl::gpu {
using namespace glm;
using uint = std::uint32_t;
}  // namespace tl::gpu
#define TL_NAMESPACE_BEGIN namespace tl::gpu {
#define TL_NAMESPACE_END }
#define TL_IN(T) const T&
#define TL_OUT(T) T&
#define TL_INOUT(T) T&
#define TL_FN inline
#define TL_CONST constexpr
#define TL_PRECISE
#else
#define TL_NAMESPACE_BEGIN
#define TL_NAMESPACE_END
#define TL_IN(T) in T
#define TL_OUT(T) out T
#define TL_INOUT(T) inout T
#define TL_FN
#define TL_CONST const
#define TL_PRECISE precise
#endif

#endif  // TL_COMPAT_H
