#version 450 core
// tile_clamp.comp: raw per-tile counters of the atomic tiler -> the headers the fragment pass
// reads: (t * D, min(count, D), count - min(count, D), 0).
#include "tile_cull_common.glsl"

layout(local_size_x = TL_CLAMP_GROUP_SIZE) in;

layout(std430, binding = 1) writeonly buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };
layout(std430, binding = 5) readonly buffer TileCountBlock { uint tileCounts[]; };

void main() {
    uint t = gl_GlobalInvocationID.x;
    if (t >= tileCount()) return;
    uint c = tileCounts[t];
    uint kept = min(c, uDepth);
    tileHeaders[t].data = uvec4(t * uDepth, kept, c - kept, 0u);
}
