#version 450 core
// cluster_summary.comp: per screen tile, a summary of its clusters for the overlays and the stats
// readback: uvec4(saturated clusters (drop: count == tile depth), most lights in one of its clusters, lights dropped over its clusters,
// occupied slices). The count / saturation heatmaps read it like a tile header
// (GpuTileHeader: .y count, .z dropped).
#include "cluster_common.glsl"
#include "tile_cull_shared.h"

layout(local_size_x = 64) in;

layout(location = 9) uniform uint uScanLimit;   // TL_LOC_SCAN_LIMIT: the tile depth under drop, 0 = unbounded

layout(std430, binding = 1) readonly buffer ClusterHeaderBlock { GpuTileHeader clusterHeaders[]; };
layout(std430, binding = 10) readonly buffer ClusterOccupancyBlock { uvec2 occupancy[]; };
layout(std430, binding = 11) writeonly buffer ClusterSummaryBlock { uvec4 summary[]; };

void main() {
    uint t = gl_GlobalInvocationID.x;
    if (t >= uFrame.viewport.w * uFrame.counts.z) return;
    uint mx = 0u, dropped = 0u, saturated = 0u;
    for (uint k = 0u; k < uSlices; ++k) {
        uvec4 h = clusterHeaders[clusterIndex(t, k)].data;
        mx = max(mx, h.y);
        dropped += h.z;
        if (uScanLimit != 0u && h.y >= uScanLimit) ++saturated;
    }
    uvec2 o = occupancy[t];
    summary[t] = uvec4(saturated, mx, dropped, uint(bitCount(o.x) + bitCount(o.y)));
}
