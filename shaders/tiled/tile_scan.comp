#version 450 core
// tile_scan.comp: unbounded lists, pass 2 — exclusive prefix sum of the per-tile counts into
// the header offsets, on the GPU (one workgroup of TL_SCAN_GROUP_SIZE threads; each thread
// sums a contiguous chunk of tiles, the chunk sums are scanned in shared memory, then each
// thread writes its chunk). The index list has a fixed capacity (the renderer grows it from
// the delayed readback of the total): a tile that would run past it keeps what fits and
// counts the rest as dropped, so nothing is ever written out of bounds.
// uScanLimit > 0 (the clustered renderer's drop policy): an entry keeps at most that many and
// counts the rest as dropped; the offsets advance by what is kept.
// cullStats.y = total references kept (before the capacity clamp), for the capacity growth.
#include "tile_cull_common.glsl"

layout(local_size_x = TL_SCAN_GROUP_SIZE) in;

layout(std430, binding = 1) writeonly buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };
layout(std430, binding = 5) readonly buffer TileCountBlock { uint tileCounts[]; };

shared uint sScan[TL_SCAN_GROUP_SIZE];

uint limited(uint c) { return uScanLimit == 0u ? c : min(c, uScanLimit); }

void main() {
    const uint N = TL_SCAN_GROUP_SIZE;
    uint lid = gl_LocalInvocationID.x;
    uint tiles = uScanTiles != 0u ? uScanTiles : tileCount();   // coarse lists: their own count
    uint chunk = (tiles + N - 1u) / N;
    uint t0 = min(lid * chunk, tiles);
    uint t1 = min(t0 + chunk, tiles);
    uint sum = 0u;
    for (uint t = t0; t < t1; ++t) sum += limited(tileCounts[t]);
    sScan[lid] = sum;
    barrier();
    for (uint o = 1u; o < N; o <<= 1u) {
        uint v = lid >= o ? sScan[lid - o] : 0u;
        barrier();
        sScan[lid] += v;
        barrier();
    }
    uint offset = sScan[lid] - sum;   // exclusive
    for (uint t = t0; t < t1; ++t) {
        uint c = tileCounts[t];
        uint k = limited(c);
        uint fits = offset >= uCapacity ? 0u : min(k, uCapacity - offset);
        tileHeaders[t].data = uvec4(min(offset, uCapacity), fits, c - fits, 0u);
        offset += k;
    }
    if (lid == N - 1u) cullStats.y = sScan[N - 1u];
}
