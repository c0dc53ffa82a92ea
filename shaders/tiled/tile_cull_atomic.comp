#version 450 core
// tile_cull_atomic.comp: the thesis's GPU tiler (tiled-gpu-atomic). One thread per light:
// it computes the light's tile rectangle and appends the light to every tile in it with
// atomicAdd on that tile's counter. Counters are cleared before this dispatch (by the
// renderer, glClearNamedBufferSubData). The order inside a tile depends on thread timing.
//   TL_PASS_DROP   slot = atomicAdd(count[t]); written at t * D + slot when slot < D (the raw
//                  count keeps growing: tile_clamp.comp turns it into kept + dropped)
//   TL_PASS_COUNT  unbounded pass 1: atomicAdd(count[t]) only (then tile_scan.comp)
//   TL_PASS_FILL   unbounded pass 3: slot = atomicAdd(cursor[t]), written at the scanned
//                  offset when slot < the header's (possibly capacity-clamped) count
// Depth bounds (uDepthMode): a tile of the rect is skipped when the light fails its
// depthBoundsPass() (tile_cull_common.glsl).
#include "tile_cull_common.glsl"

layout(local_size_x = TL_ATOMIC_GROUP_SIZE) in;

layout(std430, binding = 1) readonly buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };
layout(std430, binding = 2) writeonly buffer TileIndexBlock { uint tileIndices[]; };
layout(std430, binding = 5) buffer TileCountBlock { uint tileCounts[]; };
layout(std430, binding = 6) buffer TileCursorBlock { uint tileCursors[]; };

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (id >= uFrame.counts.x) return;
    bool visible;
    vec4 L = lights[id].posRadius, rect;
    vec3 c;
    ivec4 r = lightTileRect(L, visible, rect, c);
    if (visible && uPass != TL_PASS_FILL) atomicAdd(cullStats.x, 1u);
    for (int ty = r.y; ty <= r.w; ++ty) {
        for (int tx = r.x; tx <= r.z; ++tx) {
            uint t = uint(ty) * tilesX() + uint(tx);
            if (!depthBoundsPass(c, L.w, t)) continue;
            if (uPass == TL_PASS_DROP) {
                uint slot = atomicAdd(tileCounts[t], 1u);
                if (slot < uDepth) tileIndices[t * uDepth + slot] = id;
            } else if (uPass == TL_PASS_COUNT) {
                atomicAdd(tileCounts[t], 1u);
            } else {
                uvec4 h = tileHeaders[t].data;
                uint slot = atomicAdd(tileCursors[t], 1u);
                if (slot < h.y) tileIndices[h.x + slot] = id;
            }
        }
    }
}
