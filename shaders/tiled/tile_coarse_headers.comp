#version 450 core
// tile_coarse_headers.comp: two levels, after the coarse fill — one thread per coarse tile joins
// its chunks' entries (tile_cull.comp TL_LEVEL_COARSE: entry c * chunks + j, laid out one after
// the other by tile_scan.comp) into the coarse tile's list header (offset of its first chunk, total
// kept, total dropped), which the fine tiles read. Any dropped entry (the coarse capacity ran out)
// makes the header's dropped count non-zero, and the fine tiles then test all lights.
#include "tile_cull_common.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 1) readonly buffer EntryHeaderBlock { GpuTileHeader entryHeaders[]; };
layout(std430, binding = 7) writeonly buffer CoarseHeaderBlock { GpuTileHeader coarseHeaders[]; };

void main() {
    uint c = gl_GlobalInvocationID.x;
    if (c >= uCoarseGrid.x * uCoarseGrid.y) return;
    uint first = c * uCoarseChunks;
    uint kept = 0u, dropped = 0u;
    for (uint j = 0u; j < uCoarseChunks; ++j) {
        uvec4 h = entryHeaders[first + j].data;
        kept += h.y;
        dropped += h.z;
    }
    coarseHeaders[c].data = uvec4(entryHeaders[first].data.x, kept, dropped, 0u);
}
