#version 450 core
// tile_cull.comp: the ordered GPU tiler (tiled-gpu). tile_lights.comp first turns each light into
// a record (its tile rect by the shared bounds maths, view distance, radius); then one workgroup per tile,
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
// Depth bounds (uDepthMode, tile_cull_common.glsl): a light that hits the tile's rect must
// also pass depthBoundsPass() against tile_depth.comp's range / mask.
// Exact counts (uRectCounts, depth bounds off; fine and one-level tiles): tileCounts[t] already
// holds the tile's hit count (tile_rect_counts.comp), so the tile stops testing once it has
// written min(count, room) ids, and drop / importance take their total from it instead of
// testing the rest of the lights only to count them. Unbounded lists skip the count pass.
// The visible-light count is tile_lights.comp's.
// Two levels (uLevel, for many lights; see TiledGpuRenderer.h):
//   TL_LEVEL_ONE     the workgroup's tile tests all lights
//   TL_LEVEL_COARSE  the workgroup is (coarse tile = TL_COARSE_FACTOR^2 fine tiles, chunk of
//                    TL_COARSE_CHUNK lights), the buffers bound are the coarse entries': count /
//                    fill (unbounded) of the chunk's lights whose fine tile rect meets the coarse
//                    tile's fine tiles; no depth bounds. tile_coarse_headers.comp then joins a
//                    coarse tile's chunks (consecutive after the scan) into its list header.
//                    Chunks spread 1M lights over coarse tiles x 245 workgroups instead of one
//                    workgroup per coarse tile looping over all of them.
//   TL_LEVEL_FINE    the fine tile tests only its coarse tile's list (ascending ids, a superset
//                    of its hits by construction), so its list is the one-level list exactly;
//                    a coarse tile whose list overflowed its capacity falls back to all lights
#include "tile_cull_common.glsl"

layout(local_size_x = TL_CULL_GROUP_SIZE) in;

layout(std430, binding = 1) buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };
layout(std430, binding = 2) writeonly buffer TileIndexBlock { uint tileIndices[]; };
layout(std430, binding = 5) buffer TileCountBlock { uint tileCounts[]; };
layout(std430, binding = 7) readonly buffer CoarseHeaderBlock { GpuTileHeader coarseHeaders[]; };
layout(std430, binding = 8) readonly buffer CoarseIndexBlock { uint coarseIndices[]; };
layout(std430, binding = 12) readonly buffer LightRecordBlock { uvec4 lightRecords[]; };   // tile_lights.comp

const uint N = TL_CULL_GROUP_SIZE;
shared vec4 sLights[N];    // importance only: the light itself
shared float sPower[N];    //   and its power (tl_lightPower)
shared uvec4 sRec[N];      // its record: tile rect, view distance, radius
shared uint sIds[N];
shared uint sScan[N];
shared uint sHist[256];
shared uint sSel[2];
shared uint sTail;
#include "hit_rank.glsl"   // hitRank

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

// The lights this workgroup tests: all of them, or (TL_LEVEL_FINE) its coarse tile's list.
uint gSrcOffset = 0u;
uint gSrcBase = 0u;    // TL_LEVEL_COARSE: the first light id of this workgroup's chunk
bool gFromList = false;
uint sourceId(uint k) { return gFromList ? coarseIndices[gSrcOffset + k] : gSrcBase + k; }

// Stages source entry k = b + lid (when it exists); uniform control flow only. Returns its id.
uint stage(uint k, uint srcCount) {
    if (k < srcCount) {
        uint id = sourceId(k);
        sIds[gl_LocalInvocationID.x] = id;
        sRec[gl_LocalInvocationID.x] = lightRecords[id];
        if (uPass == TL_PASS_IMPORTANCE) {
            sLights[gl_LocalInvocationID.x] = lights[id].posRadius;
            sPower[gl_LocalInvocationID.x] = tl_lightPower(lights[id].colorIntensity);
        }
    }
    barrier();
    return k < srcCount ? sIds[gl_LocalInvocationID.x] : 0u;
}

// Does the staged light touch the fine tiles range.xy..range.zw (one tile, or a coarse tile's)
// and pass tile t's depth bounds? impBits: its importance for the tile (float bits,
// order-preserving as it is >= 0).
// The rect and depth come from the light's record (computed once per light by tile_lights.comp
// with the same lightTileRect), so a test is a few integer compares.
bool testRecord(uvec4 rec, uvec4 range, uint t) {
    ivec4 r = recordTileRect(rec);
    bool hit = int(range.z) >= r.x && int(range.x) <= r.z && int(range.w) >= r.y && int(range.y) <= r.w;
    if (hit && uLevel != TL_LEVEL_COARSE) hit = depthBoundsPassD(uintBitsToFloat(rec.z), uintBitsToFloat(rec.w), t);
    return hit;
}

bool testStaged(uvec4 range, uint t, out uint impBits) {
    uvec4 rec = sRec[gl_LocalInvocationID.x];
    bool hit = testRecord(rec, range, t);
    impBits = 0u;
    if (hit && uPass == TL_PASS_IMPORTANCE) {
        vec4 L = sLights[gl_LocalInvocationID.x];
        precise vec4 rect;
        precise vec3 c;
        bool v;
        lightTileRect(L, v, rect, c);
        precise float imp = tileImportance(rect, c, L.w, sPower[gl_LocalInvocationID.x], range.xy);
        if (uImportanceDepth != 0u) {   // (depth bounds off: the range only ranks, it does not cull)
            float zmin = uintBitsToFloat(tileDepth[t].x), zmax = uintBitsToFloat(tileDepth[t].y);
            precise float d = uintBitsToFloat(rec.z), pad = TL_DEPTH_PAD * (abs(d) + L.w);
            precise float hiD = d + L.w + pad, loD = d - L.w - pad;   // (precise: see tileImportance)
            if (zmin > zmax || hiD < zmin || loD > zmax) imp = 0.0;
        }
        impBits = floatBitsToUint(imp);
    }
    return hit;
}

void main() {
    uint lid = gl_LocalInvocationID.x;
    uvec2 tile = gl_WorkGroupID.xy;
    uint t;
    uvec4 range;   // fine tiles x0, y0, x1, y1 this workgroup covers
    uint lightCount = uFrame.counts.x;   // from here on: the number of source entries
    if (uLevel == TL_LEVEL_COARSE) {
        // Workgroup (coarse tile c, chunk j): lights j*TL_COARSE_CHUNK.. into entry c * chunks + j,
        // so the scan over entries lays each coarse tile's chunks out one after the other.
        uint c = gl_WorkGroupID.x, j = gl_WorkGroupID.y;
        t = c * uCoarseChunks + j;
        uvec2 f0 = uvec2(c % uCoarseGrid.x, c / uCoarseGrid.x) * TL_COARSE_FACTOR;
        range = uvec4(f0, min(f0 + uvec2(TL_COARSE_FACTOR - 1u), uvec2(tilesX(), tilesY()) - 1u));
        gSrcBase = j * TL_COARSE_CHUNK;
        lightCount = min(TL_COARSE_CHUNK, lightCount - min(gSrcBase, lightCount));
    } else {
        t = tile.y * tilesX() + tile.x;
        range = uvec4(tile, tile);
    }
    if (uLevel == TL_LEVEL_FINE) {
        uvec4 ch = coarseHeaders[(tile.y / TL_COARSE_FACTOR) * uCoarseGrid.x + tile.x / TL_COARSE_FACTOR].data;
        if (ch.z == 0u) {   // complete coarse list (else: it overflowed, test all lights)
            gFromList = true;
            gSrcOffset = ch.x;
            lightCount = ch.y;
        }
    }
    // Where this tile's list goes and how much of it may be written.
    uint offset = t * uDepth;
    uint room = uDepth;
    if (uPass == TL_PASS_FILL) {
        uvec4 h = tileHeaders[t].data;
        offset = h.x;
        room = h.y;
    }
    if (lid == 0u) sTail = 0u;
    bool exact = uRectCounts != 0u && uLevel != TL_LEVEL_COARSE;
    uint known = exact ? tileCounts[t] : 0u;   // the tile's hit count, when exact
    uint base = 0u;   // hits in earlier batches (uniform across the group)
    // Batches that write ids: until the list is full (count pass: none) or, with exact counts,
    // every hit is found. Then only counting is left (drop: the dropped count; importance: the
    // total that decides the selection below; fill: nothing), so the rest runs without staging
    // or barriers — and with exact counts not at all.
    uint b = 0u;
    uint want = exact ? min(room, known) : room;
    bool writing = uPass != TL_PASS_COUNT && want > 0u;
    for (; writing && b < lightCount; b += N) {
        uint k = b + lid;
        uint id = stage(k, lightCount);
        bool hit = false;
        uint bits;
        if (k < lightCount) hit = testStaged(range, t, bits);
        uint total;
        uint rank = hitRank(hit, total);
        if (hit && base + rank < room) tileIndices[offset + base + rank] = id;
        base += total;
        writing = base < want;
    }
    if (exact) {
        base = known;
    } else if (uPass != TL_PASS_FILL && b < lightCount) {
        uint hits = 0u;
        for (uint k = b + lid; k < lightCount; k += N)
            hits += testRecord(lightRecords[sourceId(k)], range, t) ? 1u : 0u;
        barrier();
        if (hits != 0u) atomicAdd(sTail, hits);
        barrier();
        base += sTail;
    }

    uint rewritten = uDepth;
    if (uPass == TL_PASS_IMPORTANCE && base > uDepth) {
        // Radix select of the D-th largest importance among this tile's lights.
        uint prefix = 0u, mask = 0u, need = uDepth;
        for (int shift = 24; shift >= 0; shift -= 8) {
            sHist[lid] = 0u;    // N == 256 bins
            barrier();
            for (uint b = 0u; b < lightCount; b += N) {
                uint k = b + lid;
                stage(k, lightCount);
                uint bits;
                if (k < lightCount && testStaged(range, t, bits) && (bits & mask) == prefix)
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
        // Keep importance > T, and the first `need` ties at T in ascending id. (The first pass's
        // writes to the same slots, by other invocations, are ordered before the rewrite's.)
        memoryBarrierBuffer();
        barrier();
        uint keptBase = 0u, eqBase = 0u;
        for (uint b = 0u; b < lightCount; b += N) {
            uint k = b + lid;
            uint id = stage(k, lightCount);
            bool hit = false;
            uint bits = 0u;
            if (k < lightCount) hit = testStaged(range, t, bits);
            bool above = hit && bits > prefix;
            bool eq = hit && bits == prefix;
            uint eqTotal, keptTotal;
            uint eqIncl = scanInclusive(eq ? 1u : 0u, eqTotal);
            bool keep = above || (eq && eqBase + eqIncl - 1u < need);
            uint keptIncl = scanInclusive(keep ? 1u : 0u, keptTotal);
            if (keep && keptBase + keptIncl - 1u < uDepth) tileIndices[offset + keptBase + keptIncl - 1u] = id;
            keptBase += keptTotal;
            eqBase += eqTotal;
        }
        // The list is what the rewrite wrote (never a stale id of the first pass, should the
        // passes ever classify a light differently): D ids when they agree.
        rewritten = min(keptBase, uDepth);
    }

    if (lid == 0u) {
        if (uPass == TL_PASS_DROP || uPass == TL_PASS_IMPORTANCE) {
            uint kept = min(min(base, uDepth), rewritten);
            tileHeaders[t].data = uvec4(offset, kept, base - kept, 0u);
        } else if (uPass == TL_PASS_COUNT) {
            tileCounts[t] = base;
        }
    }
}
