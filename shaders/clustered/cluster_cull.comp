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
        if (uPass == TL_PASS_FILL) {
            m = mask;
            while (m != uvec2(0u)) {
                uint k = m.x != 0u ? uint(findLSB(m.x)) : 32u + uint(findLSB(m.y));
                if (k < 32u) m.x &= m.x - 1u; else m.y &= m.y - 1u;
                uint pos = sBase[k] + uint(bitCount(sHit[k * W + word] & below));
                for (uint w = 0u; w < word; ++w) pos += uint(bitCount(sHit[k * W + w]));
                uvec4 h = clusterHeaders[clusterIndex(t, k)].data;
                if (pos < h.y) clusterIndices[h.x + pos] = id;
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
    if (uPass == TL_PASS_COUNT && lid < uSlices) clusterCounts[clusterIndex(t, lid)] = sBase[lid];
    if (lid == 0u && firstTile && uPass == TL_PASS_COUNT) cullStats.x = sVisible;
}
