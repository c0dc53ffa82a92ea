#version 450 core
// cluster_mark.frag: marks the clusters the transparent surfaces reach (they are not in the depth
// buffer). Drawn over the transparent draws after cluster_occupancy.comp, depth-tested against the
// opaque depth without writing it, no colour; early fragment tests so hidden fragments mark
// nothing. The slice comes from gl_FragCoord.z exactly as clustered_forward.frag computes it, and a
// distance within 1e-5 of a boundary marks both slices (cluster_occupancy.comp).
#include "cluster_common.glsl"

layout(early_fragment_tests) in;

layout(std430, binding = 10) buffer ClusterOccupancyBlock { uvec2 occupancy[]; };

void main() {
    uvec2 tile = uvec2(gl_FragCoord.xy) / uFrame.viewport.z;
    uint t = tile.y * uFrame.viewport.w + tile.x;
    float d = viewDistance(gl_FragCoord.z);
    uvec2 m = tl_sliceRangeMask(clusterSliceOf(d * (1.0 - 1e-5)), clusterSliceOf(d * (1.0 + 1e-5)));
    if (m.x != 0u) atomicOr(occupancy[t].x, m.x);
    if (m.y != 0u) atomicOr(occupancy[t].y, m.y);
}
