// tile_lists.glsl: read access to per-tile light lists, whoever built them (CPU or
// compute). Two layouts, chosen by the TL_TILE_LAYOUT_TEX3D permutation:
//   texture3d (the thesis): usampler3D tilesX x tilesY x (D+1); layer 0 = count,
//                           layers 1..count = light indices
//   compact:                GpuTileHeader[tile] = (offset, count, dropped, -) and one
//                           flat index list
#ifndef TL_TILE_LISTS_GLSL
#define TL_TILE_LISTS_GLSL
#include "gpu_shared.h"

#if TL_TILE_LAYOUT_TEX3D
layout(binding = 2) uniform usampler3D uTileTex;   // TL_TEX_TILE3D
#else
layout(std430, binding = 1) readonly buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };
layout(std430, binding = 2) readonly buffer TileIndexBlock { uint tileIndices[]; };
#endif

uvec2 tileOfFragment(vec2 fragCoord) {
    uint S = uFrame.viewport.z;
    return uvec2(fragCoord) / S;
}

struct TileRef { uvec2 tile; uint offset; uint count; uint dropped; };

TileRef tileRef(uvec2 t) {
    TileRef r;
    r.tile = t;
#if TL_TILE_LAYOUT_TEX3D
    r.offset = 0u;
    r.count = texelFetch(uTileTex, ivec3(t, 0), 0).r;
    r.dropped = 0u;
#else
    uvec4 h = tileHeaders[t.y * uFrame.viewport.w + t.x].data;
    r.offset = h.x;
    r.count = h.y;
    r.dropped = h.z;
#endif
    return r;
}

uint tileLight(TileRef r, uint i) {
#if TL_TILE_LAYOUT_TEX3D
    return texelFetch(uTileTex, ivec3(r.tile, int(i) + 1), 0).r;
#else
    return tileIndices[r.offset + i];
#endif
}

#endif
