#version 450 core
// cluster_cull.comp: the clustered renderer's GPU light assignment. One workgroup per screen
// tile, TL_CULL_GROUP_SIZE threads; lights go by in batches staged in shared memory (as
// tile_cull.comp). Each thread reads one light's record from cluster_lights.comp (its tile rect by
// the same bounds maths as every tiler, and its padded slice range), tests the rect against the
// tile and keeps only the slices of this tile that hold geometry (cluster_occupancy.comp). For each of
// those slices the light sets its bit in a shared per-slice hit mask (atomicOr: the result does
// not depend on timing); the light's slot in slice k's list is then the number of hits of lower
// lane in that mask plus the hits of earlier batches — so lists come out in ascending light id,
// with no global atomics, identical every run and equal to the CPU's (binning::binClusters).
//   TL_PASS_COUNT  per cluster: raw count of lights -> clusterCounts (then tile_scan.comp with
//                  uScanLimit = D for drop, 0 for unbounded, makes (offset, kept, dropped))
//   TL_PASS_FILL   writes ids at the scanned offsets, up to the kept count
//   TL_PASS_IMPORTANCE  fill as above for clusters that did not overflow; each overflowing
//                  cluster then finds the D-th largest importance T among its lights (tile
//                  coverage x r / max(|c|, near) x power, tileImportance()) by a 4 x 8-bit radix select in
//                  shared memory and writes importance > T, then ties at T by ascending id
//                  (the CPU's rule), in ascending id
// Two levels (uLevel, many lights; as tile_cull.comp):
//   TL_LEVEL_ONE     each tile's workgroup tests every light's record
//   TL_LEVEL_COARSE  the workgroup is a coarse tile (TL_COARSE_FACTOR^2 screen tiles) and a chunk of
//                    TL_COARSE_CHUNK lights; the buffers bound at 1/2/5 are the coarse entries':
//                    count / fill of every light of the chunk whose tile rect
//                    meets the coarse tile and whose slice range meets a slice occupied in one of its
//                    tiles (a superset of every cluster hit below it), ascending ids
//   TL_LEVEL_FINE    a tile tests only its coarse tile's list (bound at 7/8), so its lists are the
//                    one-level lists exactly; a coarse list that overflowed its capacity: all lights
#include "tile_cull_common.glsl"
#include "cluster_common.glsl"

layout(local_size_x = TL_CULL_GROUP_SIZE) in;

layout(std430, binding = 1) buffer ClusterHeaderBlock { GpuTileHeader clusterHeaders[]; };   // (importance may shorten a list)
layout(std430, binding = 2) writeonly buffer ClusterIndexBlock { uint clusterIndices[]; };
layout(std430, binding = 5) writeonly buffer ClusterCountBlock { uint clusterCounts[]; };
layout(std430, binding = 10) readonly buffer ClusterOccupancyBlock { uvec2 occupancy[]; };
layout(std430, binding = 7) readonly buffer CoarseHeaderBlock { GpuTileHeader coarseHeaders[]; };
layout(std430, binding = 8) readonly buffer CoarseIndexBlock { uint coarseIndices[]; };
layout(std430, binding = 12) readonly buffer ClusterLightBlock { uvec4 lightRecords[]; };

const uint N = TL_CULL_GROUP_SIZE;
const uint W = N / 32u;   // words of a batch's hit mask
shared uvec4 sLights[N];
shared uint sHit[TL_MAX_CLUSTER_SLICES * W];   // slice k, word w: sHit[k * W + w]
shared uint sBase[TL_MAX_CLUSTER_SLICES];
shared uint sVisible;
shared uint sScan[N];
shared uint sHist[256];
shared uint sSel[2];
shared uint sOcc[2];

// The lights a tile tests: all of them, or (TL_LEVEL_FINE) its coarse tile's list.
uint gSrcOffset = 0u;
bool gFromList = false;
uint sourceId(uint k) { return gFromList ? coarseIndices[gSrcOffset + k] : k; }

// Inclusive scan of v over the workgroup (uniform control flow only); total = sum of all.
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

// Light `id` in slice k of tile `tile`: its importance bits (order-preserving, >= 0), or
// 0xffffffff when it is not a candidate of that cluster.
const uint NOT_CANDIDATE = 0xffffffffu;
uint importanceIn(uint id, uvec2 tile, uint k) {
    uvec4 rec = lightRecords[id];
    uvec2 lo = uvec2(rec.x & 0xffffu, rec.x >> 16u), hi = uvec2(rec.y & 0xffffu, rec.y >> 16u);
    if (!(all(greaterThanEqual(tile, lo)) && all(lessThanEqual(tile, hi)) && lo.x <= hi.x)) return NOT_CANDIDATE;
    if (k < (rec.z & 0xffu) || k > (rec.z >> 8u)) return NOT_CANDIDATE;
    vec4 L = lights[id].posRadius;
    bool visible;
    precise vec4 rect;   // (precise: as tileImportance says)
    precise vec3 c;
    lightTileRect(L, visible, rect, c);
    precise float imp = tileImportance(rect, c, L.w, tl_lightPower(lights[id].colorIntensity), tile);
    return floatBitsToUint(imp);
}

// TL_LEVEL_COARSE: count (pass COUNT) or write (pass FILL, at the scanned offsets) the coarse
// tile's candidate lights. Coarse tile 0 sees every light and counts the visible ones.
// Workgroup (coarse tile c, chunk j of TL_COARSE_CHUNK lights) -> entry c * chunks + j; the scan
// lays a coarse tile's chunks out one after the other and tile_coarse_headers.comp joins them.
void coarseMain() {
    uint lid = gl_LocalInvocationID.x;
    uint c = gl_WorkGroupID.x, j = gl_WorkGroupID.y;
    uint t = c * uCoarseChunks + j;
    uvec2 f0 = uvec2(c % uCoarseGrid.x, c / uCoarseGrid.x) * TL_COARSE_FACTOR;
    uvec2 f1 = min(f0 + uvec2(TL_COARSE_FACTOR - 1u), uvec2(tilesX(), tilesY()) - 1u);
    uvec2 span = f1 - f0 + 1u;
    if (lid < 2u) sOcc[lid] = 0u;
    if (lid == 0u) sVisible = 0u;
    barrier();
    for (uint i = lid; i < span.x * span.y; i += N) {   // the union of its tiles' occupied slices
        uvec2 f = f0 + uvec2(i % span.x, i / span.x);
        uvec2 o = occupancy[f.y * tilesX() + f.x];
        atomicOr(sOcc[0], o.x);
        atomicOr(sOcc[1], o.y);
    }
    barrier();
    uvec2 occ = uvec2(sOcc[0], sOcc[1]);
    bool firstTile = c == 0u;   // counts the visible lights of its chunk
    uint offset = 0u, room = 0u;
    if (uPass == TL_PASS_FILL) {
        uvec4 h = clusterHeaders[t].data;
        offset = h.x;
        room = h.y;
    }
    uint first = j * TL_COARSE_CHUNK;
    uint lightCount = min(uFrame.counts.x, first + TL_COARSE_CHUNK);
    uint base = 0u;
    for (uint b = first; b < lightCount; b += N) {
        uint id = b + lid;
        bool hit = false;
        if (id < lightCount) {
            uvec4 rec = lightRecords[id];
            if (rec.w != 0u && firstTile) atomicAdd(sVisible, 1u);
            uvec2 lo = uvec2(rec.x & 0xffffu, rec.x >> 16u), hi = uvec2(rec.y & 0xffffu, rec.y >> 16u);
            hit = lo.x <= hi.x && all(lessThanEqual(lo, f1)) && all(greaterThanEqual(hi, f0)) &&
                  (tl_sliceRangeMask(rec.z & 0xffu, rec.z >> 8u) & occ) != uvec2(0u);
        }
        uint total;
        uint incl = scanInclusive(hit ? 1u : 0u, total);
        if (hit && uPass == TL_PASS_FILL && base + incl - 1u < room) clusterIndices[offset + base + incl - 1u] = id;
        base += total;
    }
    if (lid == 0u && uPass == TL_PASS_COUNT) {
        clusterCounts[t] = base;
        if (firstTile) atomicAdd(cullStats.x, sVisible);
    }
}

void main() {
    if (uLevel == TL_LEVEL_COARSE) {
        coarseMain();
        return;
    }
    uint lid = gl_LocalInvocationID.x;
    uvec2 tile = gl_WorkGroupID.xy;
    uint t = tile.y * tilesX() + tile.x;
    uvec2 occ = occupancy[t];
    bool firstTile = t == 0u && uLevel == TL_LEVEL_ONE;   // two levels: the coarse pass counted
    if (occ == uvec2(0u) && !firstTile) {   // no geometry: every slice's count is 0
        if (uPass == TL_PASS_COUNT && lid < uSlices) clusterCounts[clusterIndex(t, lid)] = 0u;
        return;
    }
    if (lid < TL_MAX_CLUSTER_SLICES) sBase[lid] = 0u;
    for (uint i = lid; i < TL_MAX_CLUSTER_SLICES * W; i += N) sHit[i] = 0u;
    if (lid == 0u) sVisible = 0u;
    uint lightCount = uFrame.counts.x;   // from here on: the number of source entries
    if (uLevel == TL_LEVEL_FINE) {
        uvec4 ch = coarseHeaders[(tile.y / TL_COARSE_FACTOR) * uCoarseGrid.x + tile.x / TL_COARSE_FACTOR].data;
        if (ch.z == 0u) {   // complete coarse list (else it overflowed its capacity: all lights)
            gFromList = true;
            gSrcOffset = ch.x;
            lightCount = ch.y;
        }
    }
    uint word = lid >> 5u, below = (1u << (lid & 31u)) - 1u;
    for (uint b = 0u; b < lightCount; b += N) {
        uint k = b + lid;
        uint id = k < lightCount ? sourceId(k) : 0u;
        if (k < lightCount) sLights[lid] = lightRecords[id];
        barrier();
        uvec2 mask = uvec2(0u);
        if (k < lightCount) {
            uvec4 rec = sLights[lid];
            if (rec.w != 0u && firstTile) atomicAdd(sVisible, 1u);
            uvec2 lo = uvec2(rec.x & 0xffffu, rec.x >> 16u), hi = uvec2(rec.y & 0xffffu, rec.y >> 16u);
            if (all(greaterThanEqual(tile, lo)) && all(lessThanEqual(tile, hi)) && lo.x <= hi.x)
                mask = tl_sliceRangeMask(rec.z & 0xffu, rec.z >> 8u) & occ;
        }
        uvec2 m = mask;
        while (m != uvec2(0u)) {
            uint k = m.x != 0u ? uint(findLSB(m.x)) : 32u + uint(findLSB(m.y));
            if (k < 32u) m.x &= m.x - 1u; else m.y &= m.y - 1u;
            atomicOr(sHit[k * W + word], 1u << (lid & 31u));
        }
        barrier();
        if (uPass == TL_PASS_FILL || uPass == TL_PASS_IMPORTANCE) {
            m = mask;
            while (m != uvec2(0u)) {
                uint k = m.x != 0u ? uint(findLSB(m.x)) : 32u + uint(findLSB(m.y));
                if (k < 32u) m.x &= m.x - 1u; else m.y &= m.y - 1u;
                uint pos = sBase[k] + uint(bitCount(sHit[k * W + word] & below));
                for (uint w = 0u; w < word; ++w) pos += uint(bitCount(sHit[k * W + w]));
                uvec4 h = clusterHeaders[clusterIndex(t, k)].data;
                if (pos < h.y && (uPass == TL_PASS_FILL || h.z == 0u)) clusterIndices[h.x + pos] = id;
            }
        }
        barrier();
        if (lid < uSlices) {
            uint sum = 0u;
            for (uint w = 0u; w < W; ++w) {
                sum += uint(bitCount(sHit[lid * W + w]));
                sHit[lid * W + w] = 0u;
            }
            sBase[lid] += sum;
        }
        barrier();
    }
    if (uPass == TL_PASS_IMPORTANCE) {
        for (uint k = 0u; k < uSlices; ++k) {
            uvec4 h = clusterHeaders[clusterIndex(t, k)].data;   // the same for every thread
            if (h.z == 0u || h.y == 0u) continue;
            // Radix select of the h.y-th largest importance among the cluster's lights.
            uint prefix = 0u, msk = 0u, need = h.y;
            for (int shift = 24; shift >= 0; shift -= 8) {
                sHist[lid] = 0u;   // N == 256 bins
                barrier();
                for (uint b = 0u; b < lightCount; b += N) {
                    uint i = b + lid;
                    uint bits = i < lightCount ? importanceIn(sourceId(i), tile, k) : NOT_CANDIDATE;
                    if (bits != NOT_CANDIDATE && (bits & msk) == prefix) atomicAdd(sHist[(bits >> uint(shift)) & 255u], 1u);
                }
                barrier();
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
                msk |= 255u << uint(shift);
                need = sSel[1];
                barrier();
            }
            // Keep importance > T, and the first `need` ties at T in ascending id.
            uint keptBase = 0u, eqBase = 0u;
            for (uint b = 0u; b < lightCount; b += N) {
                uint i = b + lid;
                uint id = i < lightCount ? sourceId(i) : 0u;
                uint bits = i < lightCount ? importanceIn(id, tile, k) : NOT_CANDIDATE;
                bool hit = bits != NOT_CANDIDATE;
                bool above = hit && bits > prefix;
                bool eq = hit && bits == prefix;
                uint eqTotal, keptTotal;
                uint eqIncl = scanInclusive(eq ? 1u : 0u, eqTotal);
                bool keep = above || (eq && eqBase + eqIncl - 1u < need);
                uint keptIncl = scanInclusive(keep ? 1u : 0u, keptTotal);
                if (keep && keptBase + keptIncl - 1u < h.y) clusterIndices[h.x + keptBase + keptIncl - 1u] = id;
                keptBase += keptTotal;
                eqBase += eqTotal;
            }
            // The list is what the rewrite wrote (as tile_cull.comp: never unwritten slots, should
            // the passes ever classify a light differently).
            if (lid == 0u && keptBase < h.y) clusterHeaders[clusterIndex(t, k)].data = uvec4(h.x, keptBase, h.y + h.z - keptBase, h.w);
            barrier();
        }
    }
    if (uPass == TL_PASS_COUNT && lid < uSlices) clusterCounts[clusterIndex(t, lid)] = sBase[lid];
    if (lid == 0u && firstTile && uPass == TL_PASS_COUNT) cullStats.x = sVisible;
}
