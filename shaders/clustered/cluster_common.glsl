// cluster_common.glsl: what the clustered passes share — the slice table, the slice of a view
// distance (the same table comparisons as binning::ClusterGrid::sliceOf, so CPU and GPU agree
// bit for bit) and the cluster index (view distances: viewDistance() of frame.glsl).
#ifndef TL_CLUSTER_COMMON_GLSL
#define TL_CLUSTER_COMMON_GLSL
#include "frame.glsl"
#include "cluster_shared.h"

layout(location = 8) uniform uint uSlices;   // TL_LOC_SLICES

layout(std430, binding = 9) readonly buffer ClusterSliceBlock { float sliceBoundary[]; };   // slices + 1

uint clusterSliceOf(float d) {
    if (uSlices <= 1u || !(d >= sliceBoundary[1])) return 0u;
    float firstZ = sliceBoundary[1], farZ = sliceBoundary[uSlices];
    float guess = 1.0 + floor(log(d / firstZ) / log(farZ / firstZ) * float(uSlices - 1u));
    uint k = uint(clamp(guess, 0.0, float(uSlices - 1u)));
    while (k + 1u < uSlices && d >= sliceBoundary[k + 1u]) ++k;
    while (k > 0u && d < sliceBoundary[k]) --k;
    return k;
}

uint clusterIndex(uint tile, uint slice) { return tile * uSlices + slice; }

void setSliceBit(inout uvec2 m, uint k) {
    if (k < 32u) m.x |= 1u << k;
    else m.y |= 1u << (k - 32u);
}

#endif
