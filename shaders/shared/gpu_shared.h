// gpu_shared.h: the one header seen by C++ and GLSL. GPU structs (std430 / std140 safe:
// every member is 16 bytes wide or a mat4), limits and binding slots.
// C++ checks each struct's size with static_assert; GLSL declares the blocks below.
#ifndef TL_GPU_SHARED_H
#define TL_GPU_SHARED_H
#include "tl_compat.h"

TL_NAMESPACE_BEGIN

// ---- Limits ---------------------------------------------------------------------
TL_CONST uint TL_MAX_LIGHTS = 1048576u;       // 2^20 lights in one SSBO (32 MiB)
TL_CONST uint TL_MIN_TILE_SIZE = 4u;
TL_CONST uint TL_MAX_TILE_SIZE = 128u;
TL_CONST uint TL_CULL_GROUP_SIZE = 256u;      // threads per tile-cull workgroup

// ---- Binding slots -----------------------------------------------------------------
// Uniform blocks
TL_CONST uint TL_UBO_FRAME = 0u;
TL_CONST uint TL_UBO_DRAW = 1u;
// Shader storage blocks
TL_CONST uint TL_SSBO_LIGHTS = 0u;
TL_CONST uint TL_SSBO_TILE_HEADERS = 1u;      // per tile: uvec4(offset, count, dropped, flags)
TL_CONST uint TL_SSBO_TILE_INDICES = 2u;      // flat light index list
TL_CONST uint TL_SSBO_TILE_DEPTH = 3u;        // per tile: vec4(zmin, zmax, -, -) view distance
// Texture units
TL_CONST uint TL_TEX_BASE_COLOR = 0u;
TL_CONST uint TL_TEX_NORMAL = 1u;
TL_CONST uint TL_TEX_TILE3D = 2u;             // thesis layout: usampler3D, layer 0 = count
TL_CONST uint TL_TEX_DEPTH = 3u;
TL_CONST uint TL_TEX_HDR = 4u;

// ---- Flags in GpuDraw.flags.x ------------------------------------------------------
TL_CONST uint TL_DRAW_HAS_BASE_TEX = 1u;
TL_CONST uint TL_DRAW_HAS_NORMAL_TEX = 2u;
TL_CONST uint TL_DRAW_ALPHA_MASK = 4u;
TL_CONST uint TL_DRAW_ALPHA_BLEND = 8u;

// ---- Structs ---------------------------------------------------------------------
struct GpuLight {
    vec4 posRadius;       // world xyz, radius (attenuation reaches exactly 0 there)
    vec4 colorIntensity;  // linear rgb, intensity
};

// A light's power for overflow=importance: intensity x the luminance of its colour. The same
// float operations in C++ and GLSL (no fused multiply-adds), so both sides rank lights alike.
TL_FN float tl_lightPower(TL_IN(vec4) colorIntensity) {
    TL_PRECISE float lum = 0.2126f * colorIntensity.x + 0.7152f * colorIntensity.y;
    TL_PRECISE float p = colorIntensity.w * (lum + 0.0722f * colorIntensity.z);
    return p;
}

struct GpuFrame {
    mat4 view;
    mat4 proj;
    mat4 viewProj;
    vec4 cameraPos;       // world xyz, 1
    vec4 ambient;         // linear rgb, exposure
    uvec4 viewport;       // width, height, tileSize, tilesX
    uvec4 counts;         // lightCount, tileDepth, tilesY, layout (0 compact, 1 texture3d)
    vec4 clip;            // near, far, -, -
};

struct GpuDraw {
    vec4 baseColor;       // linear rgba factor
    vec4 material;        // specular, shininess, alphaCutoff, normalScale
    uvec4 flags;          // TL_DRAW_* bits, -, -, -
};

struct GpuTileHeader {
    uvec4 data;           // offset into index list, stored count, dropped count, -
};

TL_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(tl::gpu::GpuLight) == 32);
static_assert(sizeof(tl::gpu::GpuFrame) == 3 * 64 + 5 * 16);
static_assert(sizeof(tl::gpu::GpuDraw) == 48);
static_assert(sizeof(tl::gpu::GpuTileHeader) == 16);
#endif

#endif  // TL_GPU_SHARED_H
