// tests/glsl/exact_check.comp — shade/exact.h's division and square root on the GPU, for tests/gpu_test.cpp to
// compare with the CPU's IEEE instructions. Compiled at build time and marked NoContraction like the strict kernels.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Inputs { uint operands[]; };  // a0 b0 a1 b1 ...
layout(std430, binding = 1) writeonly buffer Outputs { uint results[]; };  // a0/b0 sqrt(|a0|) ...
layout(push_constant) uniform Push { uint count; } push;

#include "shade/exact.h"

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= push.count) {
    return;
  }
  float a = uintBitsToFloat(operands[2u * i]);
  float b = uintBitsToFloat(operands[2u * i + 1u]);
  results[2u * i] = floatBitsToUint(exactDiv(a, b));
  results[2u * i + 1u] = floatBitsToUint(exactSqrt(abs(a)));
}
