#version 450 core
// tile_cull.comp: the ordered GPU tiler (tiled-gpu). One workgroup per tile,
// TL_CULL_GROUP_SIZE threads. Lights go by in batches of TL_CULL_GROUP_SIZE: the batch is
// staged in shared memory, each thread tests one light against this tile (same bounds as
// the CPU), a shared-memory scan of the hit flags gives every hit its slot, and hits are
// written in ascending light id — no global atomics, the same lists every run.
//   TL_PASS_DROP        offset = tile * D; keep the first D ids, count the rest as dropped
//   TL_PASS_IMPORTANCE  as drop; a tile that overflows then finds the D-th largest
//                       importance T by a 4 x 8-bit radix select (shared histograms), and
//                       rewrites its list: importance > T, then ties at T by ascending id
//                       (CpuBinner's rule), still written in ascending id
//   TL_PASS_COUNT       unbounded pass 1: only the per-tile count (then tile_scan.comp)
//   TL_PASS_FILL        unbounded pass 3: write at the scanned header offset, up to its count
#include "tile_cull_common.glsl"

layout(local_size_x = TL_CULL_GROUP_SIZE) in;

layout(std430, binding = 1) buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };
layout(std430, binding = 2) writeonly buffer TileIndexBlock { uint tileIndices[]; };
layout(std430, binding = 5) writeonly buffer TileCountBlock { uint tileCounts[]; };

const uint N = TL_CULL_GROUP_SIZE;
shared vec4 sLights[N];
shared uint sScan[N];
shared uint sHist[256];
shared uint sSel[2];
shared uint sVisible;

// Inclusive scan of v over the workgroup (Hillis-Steele in shared memory); total = sum of all.
// Uniform control flow only.
uint scanInclusive(uint v, out uint total) {
    uint lid = gl_LocalInvocationID.x;
    sScan[lid] = v;
    barrier();
    for (uint o = 1u; o < N; o <<= 1u) {
        uint x = lid >= o ? sScan[lid - o] : 0u;
        barrier();
        sScan[lid] += x;
        barrier();
    }
    uint r = sScan[lid];
    total = sScan[N - 1u];
    barrier();
    return r;
}

// Stages light b + lid (when it exists); uniform control flow only.
void stage(uint id, uint lightCount) {
    if (id < lightCount) sLights[gl_LocalInvocationID.x] = lights[id].posRadius;
    barrier();
}

// Does the staged light touch `tile`? impBits: its importance for the tile (float bits,
// order-preserving as it is >= 0).
bool testStaged(uvec2 tile, out bool visible, out uint impBits) {
    vec4 L = sLights[gl_LocalInvocationID.x];
    vec4 rect;
    vec3 c;
    ivec4 r = lightTileRect(L, visible, rect, c);
    bool hit = int(tile.x) >= r.x && int(tile.x) <= r.z && int(tile.y) >= r.y && int(tile.y) <= r.w;
    impBits = 0u;
    if (hit && uPass == TL_PASS_IMPORTANCE) impBits = floatBitsToUint(tileImportance(rect, c, L.w, tile));
    return hit;
}

void main() {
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
        stage(id, lightCount);
        bool hit = false, visible = false;
        uint bits;
        if (id < lightCount) hit = testStaged(tile, visible, bits);
        if (visible && firstTile) atomicAdd(sVisible, 1u);   // shared memory only
        uint total;
        uint incl = scanInclusive(hit ? 1u : 0u, total);
        if (hit && uPass != TL_PASS_COUNT) {
            uint pos = base + incl - 1u;
            if (pos < room) tileIndices[offset + pos] = id;
        }
        base += total;
    }

    if (uPass == TL_PASS_IMPORTANCE && base > uDepth) {
        // Radix select of the D-th largest importance among this tile's lights.
        uint prefix = 0u, mask = 0u, need = uDepth;
        for (int shift = 24; shift >= 0; shift -= 8) {
            sHist[lid] = 0u;    // N == 256 bins
            barrier();
            for (uint b = 0u; b < lightCount; b += N) {
                uint id = b + lid;
                stage(id, lightCount);
                bool visible;
                uint bits;
                if (id < lightCount && testStaged(tile, visible, bits) && (bits & mask) == prefix)
                    atomicAdd(sHist[(bits >> uint(shift)) & 255u], 1u);
                barrier();
            }
            if (lid == 0u) {
                uint acc = 0u;
                int bin = 255;
                for (; bin > 0; --bin) {
                    if (acc + sHist[bin] >= need) break;
                    acc += sHist[bin];
                }
                sSel[0] = uint(bin);
                sSel[1] = need - acc;
            }
            barrier();
            prefix |= sSel[0] << uint(shift);
            mask |= 255u << uint(shift);
            need = sSel[1];
            barrier();
        }
        // Keep importance > T, and the first `need` ties at T in ascending id.
        uint keptBase = 0u, eqBase = 0u;
        for (uint b = 0u; b < lightCount; b += N) {
            uint id = b + lid;
            stage(id, lightCount);
            bool visible, hit = false;
            uint bits = 0u;
            if (id < lightCount) hit = testStaged(tile, visible, bits);
            bool above = hit && bits > prefix;
            bool eq = hit && bits == prefix;
            uint eqTotal, keptTotal;
            uint eqIncl = scanInclusive(eq ? 1u : 0u, eqTotal);
            bool keep = above || (eq && eqBase + eqIncl - 1u < need);
            uint keptIncl = scanInclusive(keep ? 1u : 0u, keptTotal);
            if (keep) tileIndices[offset + keptBase + keptIncl - 1u] = id;
            keptBase += keptTotal;
            eqBase += eqTotal;
        }
    }

    if (lid == 0u) {
        if (uPass == TL_PASS_DROP || uPass == TL_PASS_IMPORTANCE) {
            uint kept = min(base, uDepth);
            tileHeaders[t].data = uvec4(offset, kept, base - kept, 0u);
        } else if (uPass == TL_PASS_COUNT) {
            tileCounts[t] = base;
        }
        if (firstTile && uPass != TL_PASS_FILL) cullStats.x = sVisible;
    }
}
