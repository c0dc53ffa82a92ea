#version 450 core
// tile_refine.comp: depth bounds for CPU-built lists (tiled-cpu --depth-bounds minmax|bitmask).
// The CPU cannot see the depth buffer, so it bins by the light rects alone; after the depth
// pre-pass, tile_depth.comp reduces each tile's depth, and here one workgroup per tile reads the
// tile's uploaded list and keeps the lights whose view-depth interval passes depthBoundsPassD
// (tile_cull_common.glsl: the very test the GPU tilers use), in list order (ascending id), at the
// list's own offset. A list is only ever shortened, so the refined lists are a subset of the CPU
// lists and a superset of the lights that reach the tile's opaque samples: conservative as both
// tests are. dropped: the CPU's (lights the CPU lost to the tile depth before this test).
// The refined lists are valid for opaque surfaces only; the transparent pass reads the CPU lists.
#include "tile_cull_common.glsl"

layout(local_size_x = TL_REFINE_GROUP_SIZE) in;

// In: the CPU lists as uploaded (compact). Out: the refined lists, same offsets.
layout(std430, binding = 7) readonly buffer SourceHeaderBlock { GpuTileHeader srcHeaders[]; };   // TL_SSBO_COARSE_HEADERS
layout(std430, binding = 8) readonly buffer SourceIndexBlock { uint srcIndices[]; };              // TL_SSBO_COARSE_INDICES
layout(std430, binding = 1) writeonly buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };   // TL_SSBO_TILE_HEADERS
layout(std430, binding = 2) writeonly buffer TileIndexBlock { uint tileIndices[]; };             // TL_SSBO_TILE_INDICES

const uint N = TL_REFINE_GROUP_SIZE;
#include "hit_rank.glsl"   // hitRank

void main() {
    uint t = gl_WorkGroupID.y * tilesX() + gl_WorkGroupID.x;
    uvec4 h = srcHeaders[t].data;
    uint kept = 0u;   // uniform across the group
    for (uint b = 0u; b < h.y; b += N) {
        uint k = b + gl_LocalInvocationID.x;
        uint id = 0u;
        bool hit = false;
        if (k < h.y) {
            id = srcIndices[h.x + k];
            vec4 L = lights[id].posRadius;
            float d = -(uFrame.view * vec4(L.xyz, 1.0)).z;   // (makeLightRecord's maths)
            hit = depthBoundsPassD(d, L.w, t);
        }
        uint total;
        uint rank = hitRank(hit, total);
        if (hit) tileIndices[h.x + kept + rank] = id;
        kept += total;
    }
    if (gl_LocalInvocationID.x == 0u) tileHeaders[t].data = uvec4(h.x, kept, h.z, h.w);
}
