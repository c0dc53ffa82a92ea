// frame.glsl: the per-frame and per-draw blocks and the light SSBO, as declared in
// shaders/shared/gpu_shared.h. Included by every scene shader.
#ifndef TL_FRAME_GLSL
#define TL_FRAME_GLSL
#include "gpu_shared.h"

layout(std140, binding = 0) uniform FrameBlock { GpuFrame uFrame; };
layout(std140, binding = 1) uniform DrawBlock { GpuDraw uDraw; };
layout(std430, binding = 0) readonly buffer LightBlock { GpuLight lights[]; };

// View distance (-z) of a window depth (OpenGL NDC z in [-1, 1]): -z = P32 / (ndc + P22).
float viewDistance(float depth) {
    float ndc = depth * 2.0 - 1.0;
    return uFrame.proj[3][2] / (ndc + uFrame.proj[2][2]);
}

#endif
