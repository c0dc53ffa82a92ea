#version 450 core
// cluster_occupancy.comp: which clusters hold visible geometry. One workgroup per screen tile
// reads every depth sample of its pixels (depth_samples.glsl; with MSAA each sample stands for a
// small window-depth interval, as for the depth bounds), turns it into view distance and sets
// the bits of the slices it falls in, in a 64-bit mask per tile (uvec2). A distance within a
// relative 1e-5 of a slice boundary marks both slices: the shading pass computes the same
// distance in another shader stage, whose rounding may differ in the last bit.
// The transparent surfaces' clusters are added afterwards by cluster_mark.frag.
#include "cluster_common.glsl"
#include "tile_cull_shared.h"

layout(local_size_x = TL_OCCUPANCY_GROUP_SIZE) in;

#include "depth_samples.glsl"

layout(std430, binding = 10) writeonly buffer ClusterOccupancyBlock { uvec2 occupancy[]; };

shared uint sBits[2];

const float TL_SLICE_EPS = 1e-5;

void main() {
    const uint N = TL_OCCUPANCY_GROUP_SIZE;
    uint lid = gl_LocalInvocationID.x;
    uvec2 tile = gl_WorkGroupID.xy;
    uint t = tile.y * uFrame.viewport.w + tile.x;
    int S = int(uFrame.viewport.z);
    ivec2 p0 = ivec2(tile) * S;
    ivec2 size = min(p0 + ivec2(S), ivec2(uFrame.viewport.xy)) - p0;
#if TL_DEPTH_MSAA
    int samples = textureSamples(uDepthTex);
#else
    int samples = 1;
#endif
    uint n = uint(size.x * size.y * samples);
    if (lid < 2u) sBits[lid] = 0u;
    barrier();
    uvec2 bits = uvec2(0u);
    for (uint i = lid; i < n; i += N) {
        int s = int(i) % samples, px = int(i) / samples;
        vec2 w = sampleInterval(p0 + ivec2(px % size.x, px / size.x), s, samples);
        if (w.x > w.y) continue;
        float d0 = max(viewDistance(w.x), 0.0) * (1.0 - TL_SLICE_EPS);
        float d1 = max(viewDistance(w.y), 0.0) * (1.0 + TL_SLICE_EPS);
        bits |= tl_sliceRangeMask(clusterSliceOf(d0), clusterSliceOf(d1));
    }
    if (bits.x != 0u) atomicOr(sBits[0], bits.x);
    if (bits.y != 0u) atomicOr(sBits[1], bits.y);
    barrier();
    if (lid == 0u) occupancy[t] = uvec2(sBits[0], sBits[1]);
}
