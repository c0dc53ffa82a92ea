// frame.glsl: the per-frame and per-draw blocks and the light SSBO, as declared in
// shaders/shared/gpu_shared.h. Included by every scene shader.
#ifndef TL_FRAME_GLSL
#define TL_FRAME_GLSL
#include "gpu_shared.h"

layout(std140, binding = 0) uniform FrameBlock { GpuFrame uFrame; };
layout(std140, binding = 1) uniform DrawBlock { GpuDraw uDraw; };
layout(std430, binding = 0) readonly buffer LightBlock { GpuLight lights[]; };

#endif
