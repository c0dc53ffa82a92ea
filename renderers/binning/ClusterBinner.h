// ClusterBinner.h: clustered light assignment on the CPU (no GL) — the CPU side of
// --renderer clustered (--cluster-builder cpu), and the reference the GPU builder is tested against.
//
//   ClusterGrid: the tile grid (TileGrid.h) x `slices` depth slices, exponential in view distance
//   from near to far (shaders/shared/cluster_shared.h has the maths both sides share).
//
//   lights[i] (world xyz, r) --view--> centre c --frustum cull--> visibleLights
//        --bounds method (ScreenBounds, same as the tile binners)--> tile rect
//        --[d - r - pad, d + r + pad] (d = -c.z)--> slice range k0..k1
//        --& occupancy of each tile (slices with geometry; all when none given)-->
//        clusters (tx, ty, k) of the rect x range that hold geometry get light id i
//
//   Lists come out in ascending light id (count pass, prefix sum, fill: one thread, exact).
//   Drop: a cluster keeps its first `depth` ids, the rest are counted in dropped[c].
//   Importance: a cluster that overflows keeps its `depth` most important lights (the tile's
//   coverage by the light's rect x r / max(|c|, near), as the tile binners; ties: lower id),
//   written in ascending id, the rest counted as dropped.
//   Unbounded: no limit.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "ScreenBounds.h"
#include "TileGrid.h"

namespace tl::binning {

struct ClusterGrid {
    TileGrid tiles;
    uint32_t slices = 24;
    float nearZ = 0.1f, firstZ = 0.0f, farZ = 100.0f;   // firstZ: far edge of slice 0 (cluster_shared.h)
    std::vector<float> boundary;   // slices + 1 view distances: boundary[k] = near edge of slice k

    // firstNear > 0: slice 0 ends there (clamped into (near, far)); 0: plain exponential spacing.
    static ClusterGrid make(const TileGrid& tiles, uint32_t slices, float nearZ, float farZ, float firstNear = 0.0f);
    uint32_t clusterCount() const { return tiles.tileCount() * slices; }
    uint32_t index(uint32_t tile, uint32_t slice) const { return tile * slices + slice; }
    // Slice of view distance d (the table comparison of cluster_shared.h).
    uint32_t sliceOf(float d) const;
};

// Padding of a light's depth interval (relative to |d| + r), the same as the GPU's TL_DEPTH_PAD.
constexpr float CLUSTER_DEPTH_PAD = 2e-3f;

struct ClusterLists {
    ClusterGrid grid;
    uint32_t depth = 0;                     // capacity per cluster (Drop)
    OverflowPolicy policy = OverflowPolicy::Drop;
    std::vector<uint64_t> occupancy;        // per tile: bit k = slice k holds geometry
    std::vector<uint32_t> offset, count, dropped;   // per cluster
    std::vector<uint32_t> indices;          // cluster c: indices[offset[c] .. offset[c] + count[c])
    uint32_t visibleLights = 0;

    std::span<const uint32_t> list(uint32_t c) const { return {indices.data() + offset[c], count[c]}; }
    uint64_t totalRefs() const;
    uint64_t droppedRefs() const;
    uint32_t maxCount() const;
    uint32_t occupiedClusters() const;
    double meanCount() const;               // over occupied clusters
    uint32_t saturatedClusters() const;     // count == depth (Drop)
};

struct ClusterOptions {
    BoundsMethod bounds = BoundsMethod::Sphere;
    OverflowPolicy overflow = OverflowPolicy::Drop;
    uint32_t depth = 128;
};

// occupancy: one 64-bit mask per tile of grid.tiles, or empty = every cluster gets a list.
// lightPower (importance; ignored unless one per light): as CpuBinner::bin's.
void binClusters(std::span<const glm::vec4> lightsWorld, const glm::mat4& view, const glm::mat4& proj,
                 const ClusterGrid& grid, std::span<const uint64_t> occupancy, const ClusterOptions& options,
                 ClusterLists& out, std::span<const float> lightPower = {});

}  // namespace tl::binning
