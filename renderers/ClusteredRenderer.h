// ClusteredRenderer (--renderer clustered): clustered forward shading (Olsson, Billeter & Assarsson
// 2012) — the cure the thesis names for crowded tiles. Screen tiles (tile_size) x depth slices
// (cluster_slices, exponential in view distance from near to far; shaders/shared/cluster_shared.h)
// give 3D clusters; a fragment loops over its cluster's lights only, so a light in front of or
// behind the geometry of a tile no longer costs that tile anything.
//
// Frame:
//   depth pre-pass -> occupancy (cluster_occupancy.comp: per tile, the slices its depth samples
//   fall in, 64-bit mask; cluster_mark.frag over the transparent draws adds the slices they reach)
//   -> light assignment, only into occupied clusters, by one of (--cluster-builder):
//        gpu  cluster_lights.comp (per light: tile rect + slice range, once) -> cluster_cull.comp count -> tile_scan.comp (limit D for drop) -> cluster_cull.comp
//             fill: one workgroup per tile, lists in ascending light id, no global atomics
//        cpu  the occupancy is read back (a stall: the CPU waits for the pre-pass), then
//             binning::binClusters (GL-free, the reference the GPU is tested against), upload
//   -> per-tile summary (cluster_summary.comp: max lights in a cluster, dropped) for the
//   overlays and stats -> clustered_forward.frag (opaque, then transparent, same lists).
//
// Lists are packed (count, prefix sum, fill), so only stored references take memory; the index
// list's capacity grows from the delayed readback of the total (never a stall), and a frame that
// would exceed it keeps what fits and counts the rest as dropped (never out of bounds). Overflow:
// drop (a cluster keeps its first tile_depth lights in ascending id, the rest counted as
// dropped), importance (an overflowing cluster keeps its tile_depth most important lights, as
// the tile binners rank them; radix select on the GPU) and unbounded.
// Two levels (GPU builder, more than twoLevelThreshold() lights, default 4096, as tiled-gpu; the
// environment variable TILELAB_TWO_LEVEL_THRESHOLD overrides it): cluster_cull.comp first builds
// lists per coarse tile (TL_COARSE_FACTOR^2 tiles: lights whose rect meets it and whose slice range
// meets a slice its tiles occupy; count, scan, fill; one workgroup per coarse tile and chunk of
// 4096 lights, joined by tiled/tile_coarse_headers.comp), then each tile tests only its coarse tile's
// list, so the cost no longer grows as tiles x lights; the lists are identical to one level's. A
// coarse list past its capacity falls back to all lights; the capacity grows from the readback.
// Stats: max/mean lights per cluster (mean over occupied clusters), saturated clusters, dropped
// refs; GPU builder: from a ring of delayed readbacks (a few frames late, as tiled-gpu).
#pragma once
#include <array>

#include "ClusterBinner.h"
#include "Renderer.h"
#include "ScenePasses.h"

namespace tl {

class ClusteredRenderer final : public Renderer {
public:
    ClusteredRenderer();
    const char* name() const override { return "clustered"; }
    void render(FrameContext& ctx) override;
    bool reloadShaders(bool force) override;
    std::string shaderErrors() const override;
    // Per-tile summaries uvec4(saturated clusters, max cluster count, dropped, occupied slices): the count /
    // saturation overlays read them like tile headers. No per-tile index list (waste overlay: n/a).
    GLuint tileHeaderBuffer() const override { return mRendered ? mSummary.id() : 0; }
    // The last frame's cluster lists (GPU builder: synchronous readback, waits for the GPU).
    const binning::ClusterLists* clusterLists() const override;

    static constexpr uint32_t TWO_LEVEL_THRESHOLD = 4096;
    void setTwoLevelThreshold(uint32_t lights) { mTwoLevelThreshold = lights; }
    // Test hook: the first guess (entries) of the cluster and coarse lists' capacity, before any
    // total is known (0 = the defaults), so tests reach the first-frame growth with few lights.
    void setInitialCapacity(uint32_t entries) { mInitialCapacity = entries; }
    bool usedTwoLevel() const { return mTwoLevel; }   // in the last frame

private:
    // Readback slot: [stats uvec4][per-tile summary uvec4 x tiles]; tags (tiles).

    void configure(FrameContext& ctx);
    void occupancy(FrameContext& ctx);
    void assignGpu(FrameContext& ctx);
    void assignCpu(FrameContext& ctx);
    void summarize();
    void bindCompute(GLuint program, uint32_t pass, uint32_t level = 0) const;
    void buildCoarse();
    void scan(uint32_t level);
    bool syncCapacity(bool coarse);
    void queueReadback();
    void collectReadback(FrameContext& ctx);

    ScenePasses mPasses;
    gl::Program mShade, mOccSS, mOccMS, mMark, mLightsProg, mCull, mScan, mSummaryProg, mJoin;
    binning::ClusterGrid mGrid;
    std::vector<float> mUploadedBoundary;   // what mSlices holds
    binning::OverflowPolicy mPolicy = binning::OverflowPolicy::Drop;
    uint32_t mDepth = 1, mBounds = 0;
    bool mCpu = false, mRendered = false;
    uint64_t mBudgetEntries = 0;
    // GPU structures
    gl::Buffer mSlices, mOccupancy, mHeaders, mIndices, mCounts, mStats, mSummary, mLightRecords;
    gl::UploadRing mHeaderStaging{"clustered: cluster headers (staging)"}, mIndexStaging{"clustered: cluster light indices (staging)"};
    size_t mSliceBytes = 0, mOccBytes = 0, mHeaderBytes = 0, mIndexBytes = 0, mCountBytes = 0, mSummaryBytes = 0, mRecordBytes = 0;
    uint32_t mCapacity = 0, mWantCapacity = 0;
    // two levels
    bool mTwoLevel = false;
    uint32_t mTwoLevelThreshold = TWO_LEVEL_THRESHOLD, mCoarseX = 0, mCoarseY = 0, mCoarseChunks = 1, mCoarseCapacity = 0,
             mWantCoarse = 0;
    // per (coarse tile, chunk of TL_COARSE_CHUNK lights): headers, counts; per coarse tile: the joined headers
    gl::Buffer mCoarseHeaders, mCoarseIndices, mCoarseCounts, mCoarseStats, mCoarseTiles;
    size_t mCoarseHeaderBytes = 0, mCoarseIndexBytes = 0, mCoarseCountBytes = 0, mCoarseTileBytes = 0;
    gl::ReadbackRing mReadback{"clustered: stats readback"};
    // A new configuration's first frame waits once for its scan totals and grows the lists
    // before the fill (as TiledGpuRenderer::syncCapacity), so no early frame overflows them.
    uint64_t mSyncKey = ~uint64_t(0);
    bool mSyncFine = false, mSyncCoarse = false;
    uint32_t mInitialCapacity = 0;
    // CPU builder
    std::vector<uint64_t> mOccHost;
    std::vector<gpu::GpuTileHeader> mHeaderData;
    // clusterLists() cache (GPU) / the CPU builder's result
    mutable binning::ClusterLists mLists;
    mutable bool mListsValid = false;
};

}  // namespace tl
