#version 450 core
// tile_lights.comp: the ordered tiler's first pass, one thread per light: the light's record
// (makeLightRecord, tile_cull_common.glsl: frustum cull, the chosen bounds method, tile rect, view
// distance, radius), which every tile's workgroup in tile_cull.comp then reads instead of
// projecting the sphere again — the projection runs lights times, not tiles x lights times.
// Also counts the visible lights (cullStats.x, one atomic per workgroup) and, when uRectCounts is
// set (depth bounds off), adds the light's tile rect to a 2D difference grid (+1 at its first
// tile, -1 past its right and top edges, +1 past both) that tile_rect_counts.comp sums into each
// tile's exact count: with depth bounds off, a tile's hits are exactly the lights whose rect
// covers it, so the cull then stops once it has found them all and never tests the rest only to
// count what it drops.
#include "tile_cull_common.glsl"

layout(local_size_x = TL_LIGHTS_GROUP_SIZE) in;

layout(std430, binding = 12) writeonly buffer LightRecordBlock { uvec4 lightRecords[]; };
layout(std430, binding = 13) buffer RectDiffBlock { uint rectDiff[]; };   // TL_SSBO_RECT_COUNTS, cleared to 0

shared uint sVisible;

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (gl_LocalInvocationID.x == 0u) sVisible = 0u;
    barrier();
    if (id < uFrame.counts.x) {
        uvec4 rec = makeLightRecord(lights[id].posRadius);
        lightRecords[id] = rec;
        if (rec.x != TL_RECORD_CULLED) atomicAdd(sVisible, 1u);
        ivec4 r = recordTileRect(rec);
        if (uRectCounts != 0u && r.x <= r.z && r.y <= r.w) {
            uint W = tilesX(), H = tilesY();
            uint x0 = uint(r.x), y0 = uint(r.y), x1 = uint(r.z) + 1u, y1 = uint(r.w) + 1u;
            atomicAdd(rectDiff[y0 * W + x0], 1u);
            if (x1 < W) atomicAdd(rectDiff[y0 * W + x1], 0xffffffffu);   // -1, wrapping
            if (y1 < H) atomicAdd(rectDiff[y1 * W + x0], 0xffffffffu);
            if (x1 < W && y1 < H) atomicAdd(rectDiff[y1 * W + x1], 1u);
        }
    }
    barrier();
    if (gl_LocalInvocationID.x == 0u && sVisible != 0u) atomicAdd(cullStats.x, sVisible);
}
