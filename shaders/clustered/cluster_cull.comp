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
//                  coverage x r / max(|c|, near), tileImportance()) by a 4 x 8-bit radix select in
//                  shared memory and writes importance > T, then ties at T by ascending id
//                  (the CPU's rule), in ascending id
#include "tile_cull_common.glsl"
#include "cluster_common.glsl"

layout(local_size_x = TL_CULL_GROUP_SIZE) in;

layout(std430, binding = 1) readonly buffer ClusterHeaderBlock { GpuTileHeader clusterHeaders[]; };
layout(std430, binding = 2) writeonly buffer ClusterIndexBlock { uint clusterIndices[]; };
layout(std430, binding = 5) writeonly buffer ClusterCountBlock { uint clusterCounts[]; };
layout(std430, binding = 10) readonly buffer ClusterOccupancyBlock { uvec2 occupancy[]; };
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
    vec4 rect;
    vec3 c;
    lightTileRect(L, visible, rect, c);
    return floatBitsToUint(tileImportance(rect, c, L.w, tile));
}

void main() {
    uint lid = gl_LocalInvocationID.x;
    uvec2 tile = gl_WorkGroupID.xy;
    uint t = tile.y * tilesX() + tile.x;
    uvec2 occ = occupancy[t];
    bool firstTile = t == 0u;
    if (occ == uvec2(0u) && !firstTile) {   // no geometry: every slice's count is 0
        if (uPass == TL_PASS_COUNT && lid < uSlices) clusterCounts[clusterIndex(t, lid)] = 0u;
        return;
    }
    if (lid < TL_MAX_CLUSTER_SLICES) sBase[lid] = 0u;
    for (uint i = lid; i < TL_MAX_CLUSTER_SLICES * W; i += N) sHit[i] = 0u;
    if (lid == 0u) sVisible = 0u;
    uint lightCount = uFrame.counts.x;
    uint word = lid >> 5u, below = (1u << (lid & 31u)) - 1u;
    for (uint b = 0u; b < lightCount; b += N) {
        uint id = b + lid;
        if (id < lightCount) sLights[lid] = lightRecords[id];
        barrier();
        uvec2 mask = uvec2(0u);
        if (id < lightCount) {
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
                    uint id = b + lid;
                    uint bits = id < lightCount ? importanceIn(id, tile, k) : NOT_CANDIDATE;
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
                uint id = b + lid;
                uint bits = id < lightCount ? importanceIn(id, tile, k) : NOT_CANDIDATE;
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
        }
    }
    if (uPass == TL_PASS_COUNT && lid < uSlices) clusterCounts[clusterIndex(t, lid)] = sBase[lid];
    if (lid == 0u && firstTile && uPass == TL_PASS_COUNT) cullStats.x = sVisible;
}
