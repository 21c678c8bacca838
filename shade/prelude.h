// shade/prelude.h — the bridge that lets one header compile as C++ (with GLM) and as GLSL 4.50.
//
// Rules for every file under shade/ (the common subset; breaking one breaks one of the two compilers):
//   * free functions with by-value arguments; results come back in structs, never through out/inout parameters;
//   * no swizzles (write p.x, p.y, p.z), no operator overloading beyond GLM's vector arithmetic;
//   * float literals carry `f`, unsigned literals carry `u`;
//   * structs are built with a make*() function (GLSL has constructors, C++ has aggregates; neither spelling is shared);
//   * every function is declared with SHADE_FN so the C++ side gets `inline`; constants with SHADE_CONST
//     (constexpr in C++, const in GLSL);
//   * SHADE_NO_UNROLL before a loop asks GLSL's compilers to keep it a loop (C++ leaves the choice to the compiler);
//   * locals that feed a result are declared PRECISE: GLSL's `precise` forbids contraction into FMA, which the C++
//     side already guarantees with -ffp-contract=off.
#ifndef RADIANCE_SHADE_PRELUDE_H
#define RADIANCE_SHADE_PRELUDE_H

#ifdef __cplusplus
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>
namespace rad::shade {
using namespace glm;
using uint = std::uint32_t;
}  // namespace rad::shade
#define SHADE_BEGIN namespace rad::shade {
#define SHADE_END }
#define SHADE_FN [[gnu::always_inline]] inline
#define SHADE_ACCESSOR inline
#define SHADE_CONST constexpr
#define PRECISE
#define SHADE_NO_UNROLL
#else
#define SHADE_BEGIN
#define SHADE_END
#define SHADE_FN
#define SHADE_ACCESSOR
#define SHADE_CONST const
#extension GL_EXT_control_flow_attributes : require
#define PRECISE precise
#define SHADE_NO_UNROLL [[dont_unroll]]
#endif

#endif
