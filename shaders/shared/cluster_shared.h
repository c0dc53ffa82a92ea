// cluster_shared.h: the clustered renderer's grid maths, seen by C++ (renderers/binning/ClusterBinner,
// renderers/ClusteredRenderer) and GLSL (shaders/clustered/*), so the CPU and the GPU put a depth in
// the same slice bit for bit.
//
//   cluster (tx, ty, k) = screen tile (tx, ty) of the tile grid x depth slice k, index
//   c = (ty * tilesX + tx) * slices + k   (a tile's slices are contiguous)
//
//   Slices are spaced exponentially in view distance d (Olsson et al. 2012). Boundary 0 is the near
//   plane, boundary 1 is `first`, boundaries 1..N are exponential from first to far:
//     boundary k = first * (far/first)^((k-1)/(N-1)), k >= 1;
//   first = near * (far/near)^(1/N) makes it the plain near-to-far exponential spacing; a larger
//   first (the cluster_near setting) gives the space in front of the geometry one slice and the
//   others finer slices (the "special near slice" of Doom 2016).
//   d <= boundary 1 goes to slice 0, d >= far to slice N-1.
//   The boundaries are computed once per frame on the CPU (tl_clusterSliceBoundary, float) and
//   uploaded; both sides then find a slice by comparing against that one table
//   (tl_clusterSliceOf: a log() guess, then fixed up with table comparisons), so float differences
//   of log() between CPU and GPU never move a depth to another slice.
#ifndef TL_CLUSTER_SHARED_H
#define TL_CLUSTER_SHARED_H
#include "tl_compat.h"

TL_NAMESPACE_BEGIN

TL_CONST uint TL_MAX_CLUSTER_SLICES = 64u;    // occupancy is one 64-bit mask (uvec2) per tile
TL_CONST uint TL_SSBO_CLUSTER_SLICES = 9u;    // float[slices + 1]: slice boundaries (view distance)
TL_CONST uint TL_SSBO_CLUSTER_OCCUPANCY = 10u;// per tile: uvec2 bits of the slices holding geometry
TL_CONST uint TL_SSBO_CLUSTER_SUMMARY = 11u;  // per tile: uvec4(0, max count, dropped sum, occupied slices)
TL_CONST uint TL_SSBO_CLUSTER_LIGHTS = 12u;   // per light: uvec4 tile rect + slice range (cluster_lights.comp)
TL_CONST int TL_LOC_SLICES = 8;               // uniform uint uSlices
TL_CONST int TL_LOC_SCAN_LIMIT = 9;           // tile_scan.comp: per-entry limit (0 = none)
TL_CONST uint TL_OCCUPANCY_GROUP_SIZE = 256u;

// Boundary k (0..slices) of the slicing, as a view distance (firstZ: boundary 1; see above).
TL_FN float tl_clusterSliceBoundary(uint k, uint slices, float nearZ, float firstZ, float farZ)
{
    if (k == 0u) return nearZ;
    if (slices <= 1u) return farZ;
    return firstZ * pow(farZ / firstZ, float(k - 1u) / float(slices - 1u));
}

// Index of the 64-bit slice mask bit k: (word, bit).
TL_FN uvec2 tl_sliceBit(uint k) { return uvec2(k >> 5u, k & 31u); }

// Mask (uvec2, 64 bits) of slices k0..k1 inclusive; empty when k0 > k1.
TL_FN uvec2 tl_sliceRangeMask(uint k0, uint k1)
{
    uvec2 m = uvec2(0u, 0u);
    if (k0 > k1) return m;
    // word 0: bits 0..31
    if (k0 < 32u) {
        uint hi = k1 >= 31u ? 0xffffffffu : ((1u << (k1 + 1u)) - 1u);
        m.x = hi & ~((1u << k0) - 1u);
    }
    if (k1 >= 32u) {
        uint a = k0 > 32u ? k0 - 32u : 0u;
        uint b = k1 - 32u;
        uint hi = b >= 31u ? 0xffffffffu : ((1u << (b + 1u)) - 1u);
        m.y = hi & ~((1u << a) - 1u);
    }
    return m;
}

TL_NAMESPACE_END

#endif  // TL_CLUSTER_SHARED_H
