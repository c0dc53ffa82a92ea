// deferred_shared.h: slots and uniform locations of the deferred renderers (DeferredRenderer,
// TiledDeferredRenderer, GBuffer), seen by C++ (renderers/GBuffer.cpp, ...) and by the shaders
// under shaders/deferred/. Texture units continue after gpu_shared.h's 0..4; the GLSL side uses
// the same numbers as literals in its layout(binding = ...) (see gbuffer_read.glsl).
#ifndef TL_DEFERRED_SHARED_H
#define TL_DEFERRED_SHARED_H
#include "tl_compat.h"

TL_NAMESPACE_BEGIN

// G-buffer textures (sampler2D at MSAA 1, sampler2DMS otherwise).
TL_CONST uint TL_TEX_GBUFFER_ALBEDO_SPEC = 5u;    // RGBA16F: linear albedo rgb, specular
TL_CONST uint TL_TEX_GBUFFER_NORMAL = 6u;         // RG16: octahedral world normal, * 0.5 + 0.5
TL_CONST uint TL_TEX_GBUFFER_DEPTH_SHININESS = 7u; // RG32F: window depth at the shading point, shininess

// Image unit of the hdr colour written by the tiled-deferred compute pass.
TL_CONST uint TL_IMG_HDR = 0u;

// Uniform locations (explicit, set with glProgramUniform*).
TL_CONST int TL_LOC_INV_VIEW_PROJ = 0;            // mat4 inverse(proj * view), computed in double on the CPU

// tiled-deferred: one 16 x 16 workgroup per 16 x 16 pixel tile (the tile_size setting is not used).
TL_CONST uint TL_DEFERRED_TILE = 16u;

TL_NAMESPACE_END

#endif  // TL_DEFERRED_SHARED_H
