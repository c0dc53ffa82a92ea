#version 450 core
// tile_cull.comp: the ordered GPU tiler (tiled-gpu). One workgroup per tile,
// TL_CULL_GROUP_SIZE threads. Lights go by in batches of TL_CULL_GROUP_SIZE: the batch is
// staged in shared memory, each thread tests one light against this tile (same bounds as
// the CPU), a shared-memory scan of the hit flags gives every hit its slot, and hits are
// written in ascending light id — no global atomics, the same lists every run.
//   TL_PASS_DROP   offset = tile * D; keep the first D ids, count the rest as dropped
//   TL_PASS_COUNT  unbounded pass 1: only the per-tile count (then tile_scan.comp)
//   TL_PASS_FILL   unbounded pass 3: write at the scanned header offset, up to its count
#include "tile_cull_common.glsl"

layout(local_size_x = TL_CULL_GROUP_SIZE) in;

layout(std430, binding = 1) buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };
layout(std430, binding = 2) writeonly buffer TileIndexBlock { uint tileIndices[]; };
layout(std430, binding = 5) writeonly buffer TileCountBlock { uint tileCounts[]; };

shared vec4 sLights[TL_CULL_GROUP_SIZE];
shared uint sScan[TL_CULL_GROUP_SIZE];
shared uint sVisible;

void main() {
    const uint N = TL_CULL_GROUP_SIZE;
    uint lid = gl_LocalInvocationID.x;
    uvec2 tile = gl_WorkGroupID.xy;
    uint t = tile.y * tilesX() + tile.x;
    bool firstTile = t == 0u;
    uint lightCount = uFrame.counts.x;
    // Where this tile's list goes and how much of it may be written.
    uint offset = t * uDepth;
    uint room = uDepth;
    if (uPass == TL_PASS_FILL) {
        uvec4 h = tileHeaders[t].data;
        offset = h.x;
        room = h.y;
    }
    if (lid == 0u) sVisible = 0u;
    uint base = 0u;   // hits in earlier batches (uniform across the group)
    for (uint b = 0u; b < lightCount; b += N) {
        uint id = b + lid;
        if (id < lightCount) sLights[lid] = lights[id].posRadius;
        barrier();
        bool hit = false;
        if (id < lightCount) {
            bool visible;
            ivec4 r = lightTileRect(sLights[lid], visible);
            hit = int(tile.x) >= r.x && int(tile.x) <= r.z && int(tile.y) >= r.y && int(tile.y) <= r.w;
            if (visible && firstTile) atomicAdd(sVisible, 1u);   // shared memory only
        }
        // Inclusive scan of the hit flags (Hillis-Steele, in place).
        sScan[lid] = hit ? 1u : 0u;
        barrier();
        for (uint o = 1u; o < N; o <<= 1u) {
            uint v = lid >= o ? sScan[lid - o] : 0u;
            barrier();
            sScan[lid] += v;
            barrier();
        }
        if (hit && uPass != TL_PASS_COUNT) {
            uint pos = base + sScan[lid] - 1u;
            if (pos < room) tileIndices[offset + pos] = id;
        }
        base += sScan[N - 1u];
        barrier();   // sLights / sScan are rewritten by the next batch
    }
    if (lid == 0u) {
        if (uPass == TL_PASS_DROP) {
            uint kept = min(base, uDepth);
            tileHeaders[t].data = uvec4(offset, kept, base - kept, 0u);
        } else if (uPass == TL_PASS_COUNT) {
            tileCounts[t] = base;
        }
        if (firstTile && uPass != TL_PASS_FILL) cullStats.x = sVisible;
    }
}
