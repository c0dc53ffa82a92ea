// TiledGpuRenderer (--renderer tiled-gpu, tiled-gpu-atomic): tiled forward shading with
// the tile light lists built on the GPU by compute shaders — the thesis's chapter 8 and
// its proposed fixes. Shares the shading pass and the compact list layout (per tile
// (offset, count, dropped) headers + one flat index list) with tiled-cpu, so the
// fragment shader is the same tiled_forward.frag; differs from tiled-cpu only in who
// builds the lists, and the two modes differ in how:
//
//   tiled-gpu (Mode::Ordered, shaders/tiled/tile_lights.comp + tile_cull.comp)
//     a thread per light writes its record (tile rect, view distance, radius: the sphere
//     projection once per light), then one workgroup per tile, lights in batches staged through shared memory, a
//     shared-memory scan of the hit flags places hits: lists in ascending light id,
//     no global atomics, identical run to run and equal (as sets) to the CPU binner's
//     with refineRows off. drop / importance: one dispatch; unbounded: count, scan over tiles
//     (tile_scan.comp, one workgroup), fill.
//   tiled-gpu-atomic (Mode::Atomic, shaders/tiled/tile_cull_atomic.comp)
//     the thesis's design: one thread per light, atomicAdd on per-tile counters
//     (cleared with glClearNamedBufferSubData before the dispatch), fixed-depth lists,
//     later inserts counted as dropped; tile_clamp.comp writes the headers. Order inside
//     a tile, and with drop which lights are kept, depend on thread timing.
//     unbounded: atomic count, scan, atomic fill.
//   overflow=importance: tiled-gpu keeps each overflowing tile's D most important lights
//     (CpuBinner's importance without row refinement, ties by ascending id) via a radix
//     select in shared memory; tiled-gpu-atomic does not implement it: it falls back to
//     drop and says so once on stderr (its TileLists::policy then reads Drop).
//
// Depth bounds (--depth-bounds minmax|bitmask, both modes): the culling runs after the depth
// pre-pass. tile_depth.comp reduces each tile's opaque depth samples (every sample with MSAA)
// to a view-distance range [zmin, zmax] (tiles without geometry: empty) and, for bitmask, a
// 32-cell geometry mask over it (Harada's 2.5D culling); the cull then keeps a light only if
// its view-depth interval [z-r, z+r] (slightly padded: conservative) overlaps the range /
// its cell mask meets the tile's. Transparent surfaces are not in the opaque depth, so when
// the scene draws some, a second list set is built for the transparent pass and bound between
// the opaque and the transparent draws: the transparent draws are first rasterised into a
// MAX-blended (d, -d) target under the opaque depth test (transparent_range.frag) and reduced
// per tile (tile_transparent_range.comp) to the view-distance range of the transparent
// fragments, and the transparent lists keep the lights whose depth interval meets that range
// and its cells (the same draws mark which of 32 log-depth cells of [near, far] the tile's
// transparent fragments lie in, log_cells.glsl; the reduce makes them the tile's 32-cell mask:
// the bitmask test, so a light between two banners of a tile is left out; a tile without
// transparent fragments: an empty list). A banner in front of a
// far wall then collects the lights around the banner, not every light between the eye and the
// wall. Without the range programs (or with TILELAB_TRANSPARENT_RANGE=0, for A/B runs) the
// transparent lists fall back to the max bound only ([near, opaque zmax]; a tile without opaque
// geometry: no bound). tileLists() returns the opaque set.
//
// Two levels (tiled-gpu only), used automatically when the frame has more than
// twoLevelThreshold() lights (default TWO_LEVEL_THRESHOLD = 4096): lights are first culled
// into unbounded lists of coarse tiles (TL_COARSE_FACTOR x TL_COARSE_FACTOR = 8 x 8 fine
// tiles; count, scan, fill; no depth bounds; one workgroup per coarse tile and chunk of
// TL_COARSE_CHUNK lights, the chunks joined by tile_coarse_headers.comp), then each fine tile
// tests only its coarse tile's list. The coarse lists are in ascending id and hold every light whose fine tile
// rect meets the coarse tile (the same rect maths), so the fine lists are identical to the
// one-level ones (sets, order, dropped counts); a coarse tile whose list overflowed the
// coarse capacity (grown from the delayed readback) tests all lights for that frame. The
// cost goes from tiles x lights to coarseTiles x lights + tiles x (lights per coarse tile).
// The environment variable TILELAB_TWO_LEVEL_THRESHOLD overrides the threshold (benchmarks).
//
// Exact counts (ordered mode, depth bounds off): with no depth test a tile's hits are exactly the
// lights whose tile rect covers it, so tile_lights.comp also adds each rect to a 2D difference
// grid and tile_rect_counts.comp sums it (two prefix-sum dispatches) into every tile's count.
// The cull then stops once a tile has its min(count, depth) ids and takes the dropped count from
// it; unbounded lists skip their count pass. Saturated tiles no longer test every remaining
// candidate only to count it. Lists and dropped counts are the same as without (a test checks);
// TILELAB_RECT_COUNTS=0 turns them off (benchmarks).
//
// Unbounded lists have a GPU-side capacity (no CPU readback in the frame): a tile that
// would run past it keeps what fits and counts the rest as dropped; the capacity grows
// from the delayed readback of the frame's total.
//
// Stats (visibleLights, max/mean tile lights, saturated tiles, dropped refs) come from a
// copy of the headers made each frame into a small ring of readback buffers with a fence,
// read a few frames later when the fence has signalled (never stalls): the stats recorded
// for frame N describe an earlier frame, and are NaN until the first copy arrives.
// tileLists() (the tile dump, tests) does a synchronous readback of the current lists
// when called (it waits for the GPU).
#pragma once
#include <array>

#include "Renderer.h"
#include "ScenePasses.h"
#include "TileDepthBounds.h"
#include "TileGrid.h"

namespace tl {

class TiledGpuRenderer final : public Renderer {
public:
    enum class Mode { Ordered, Atomic };
    explicit TiledGpuRenderer(Mode mode);
    ~TiledGpuRenderer() override;
    const char* name() const override { return mMode == Mode::Ordered ? "tiled-gpu" : "tiled-gpu-atomic"; }
    void render(FrameContext& ctx) override;
    bool reloadShaders(bool force) override;
    std::string shaderErrors() const override;
    // Synchronous readback of the last frame's lists (waits for the GPU); nullptr before
    // the first frame.
    const binning::TileLists* tileLists() const override;
    // Synchronous readback of the last frame's per-tile (zmin, zmax) view distances; empty
    // when depth bounds are off. A tile without geometry has zmin > zmax.
    std::vector<glm::vec2> tileDepthBounds() const override;
    // The tile depth ranges importance ranked the opaque lists by with depth bounds off (this
    // frame's min/max pass; empty when it did not run). For tests: the CPU binner given them
    // must rank the same.
    std::vector<glm::vec2> importanceTileDepth() const;
    GLuint tileHeaderBuffer() const override { return mRendered ? mOpaque.headers.id() : 0; }
    GLuint tileIndexBuffer() const override { return mRendered ? mOpaque.indices.id() : 0; }
    // The lists for transparent surfaces: the second set (the transparent fragments' depth
    // range, or the max bound only) when the frame built one (depth bounds, importance ranking
    // without them, or setTransparentRangeAlways), else the opaque set (no depth bounds: valid for
    // any surface).
    // A second set is not valid for opaque surfaces.
    GLuint transparentHeaderBuffer() const { return !mRendered ? 0 : mTransparentLists ? mTransparent.headers.id() : mOpaque.headers.id(); }
    GLuint transparentIndexBuffer() const { return !mRendered ? 0 : mTransparentLists ? mTransparent.indices.id() : mOpaque.indices.id(); }

    // Two-level culling above this many lights (ordered mode). Test hook: set it low to
    // compare both schemes on small inputs.
    static constexpr uint32_t TWO_LEVEL_THRESHOLD = 4096;
    void setTwoLevelThreshold(uint32_t lights) { mTwoLevelThreshold = lights; }
    uint32_t twoLevelThreshold() const { return mTwoLevelThreshold; }
    bool usedTwoLevel() const { return mTwoLevel; }   // in the last frame
    // Test hook: off = count the hits by testing every candidate (the path depth bounds use).
    // Test hook: on = always (with depth bounds off), off = never; by default (and with
    // TILELAB_RECT_COUNTS unset) where they pay: unbounded lists, or >= 90 % of the tiles of the
    // last frame read back saturated (configure() says why). TILELAB_RECT_COUNTS=1 / 0: on / off.
    void setRectCounts(bool on) { mRectCountsMode = on ? 1 : -1; }
    bool usedRectCounts() const { return mRectCounts; }   // in the last frame
    // Test hook: off = transparent lists by the max bound only (also TILELAB_TRANSPARENT_RANGE=0).
    void setTransparentRange(bool on) { mTransparentRangeAllowed = on; }
    bool usedTransparentRange() const { return mTransparentRange; }   // in the last frame
    // Test hook: off = the range without its depth cells (minmax test; also TILELAB_TRANSPARENT_CELLS=0).
    void setTransparentCells(bool on) { mTransparentCellsAllowed = on; }
    // Transparent lists by their own range with depth bounds off too (tiled-deferred's
    // candidates: its opaque pixels cull by depth in the compute pass anyway). The depth texture
    // passed to cullOnly() must then be the opaque depth of the frame.
    void setTransparentRangeAlways(bool on) { mTransparentRangeAlways = on; }
    // Synchronous readback of the last frame's transparent lists (as tileLists(); nullptr without
    // a second set).
    const binning::TileLists* transparentTileLists() const;
    // Overflow-safety test hook: every index list (opaque, transparent, coarse) gets `words`
    // extra words past its capacity, filled with GUARD_WORD before the culling; guardIntact()
    // says whether the last frame left them all untouched (a synchronous readback).
    static constexpr uint32_t GUARD_WORD = 0xdeadbeefu;
    void setGuardWords(uint32_t words) { mGuardWords = words; }
    // Test hook: unbounded (and coarse) lists hold at most `entries` entries (0 = no limit), so
    // tests can reach the capacity-overflow paths with few lights.
    void setCapacityLimit(uint32_t entries) { mCapacityLimit = entries; }
    bool guardIntact() const;
    // Test hook (synchronous readback): coarse tiles of the last frame whose list overflowed
    // the coarse capacity (their fine tiles then tested all lights).
    uint32_t coarseOverflowTiles() const;
    // Only the culling passes (timed into gpu_tiling_ms) into this renderer's own lists, no
    // shading: the shadow run of the tiler comparison, tiled-deferred's candidates. Depth bounds
    // read `depthTexture` (window depth, the targets' sample count), or when 0 the depth buffer
    // the active renderer's pre-pass left in the targets.
    void cullOnly(FrameContext& ctx, GLuint depthTexture = 0);

private:
    // One set of tile lists and its scratch: the opaque lists, the transparent pass's lists
    // (depth bounds with transparency), or the coarse lists (two levels).
    struct ListSet {
        gl::Buffer headers, indices, counts, cursors, stats;
        size_t headerBytes = 0, indexBytes = 0, countBytes = 0, cursorBytes = 0;
        uint32_t capacity = 0;       // index list capacity in entries (the guard words excluded)
        uint32_t wantCapacity = 0;   // from the readback: the largest total seen
        bool sync = false;           // unbounded: wait for this frame's total before the fill (syncCapacity)
        uint32_t tiles = 0;          // as last configured (configureSet's arguments, for a regrow)
        bool hasCursors = false;
        std::string what;
    };
    // One readback slot: [stats uvec4 of opaque, coarse, transparent][headers of `tiles` tiles];
    // tags (tiles, depth, unbounded).
    static constexpr size_t READBACK_STATS = 3 * 16;

    void configure(FrameContext& ctx);
    void configureSet(ListSet& set, uint32_t tiles, uint64_t entryGuess, bool unbounded, bool cursors, const std::string& what);
    void depthBounds(FrameContext& ctx, GLuint depthTexture);
    void transparentRange(FrameContext& ctx, GLuint depthTexture);
    uint32_t transparentDepthMode() const;   // the transparent set's cull test (TL_DEPTHB_*)
    void cull(FrameContext& ctx, GLuint depthTexture = 0);
    void cullOrdered(FrameContext& ctx);
    void cullOrderedSet(ListSet& set, uint32_t depthMode, uint32_t level);
    void buildCoarse();
    void cullAtomic(FrameContext& ctx, ListSet& set, uint32_t depthMode);
    void syncCapacity(ListSet& set, uint32_t level);
    void scanTiles(const ListSet& set, uint32_t level);
    void queueReadback();
    void collectReadback(FrameContext& ctx);
    void rectCounts();
    void readLists(const ListSet& set, binning::TileLists& out) const;
    void bindCullBuffers(GLuint program, uint32_t pass, const ListSet& set, uint32_t depthMode, uint32_t level) const;

    Mode mMode;
    ScenePasses mPasses;
    gl::Program mShade, mLightsProg, mCull, mScan, mClamp, mJoin, mRectScan;
    gl::Program mRangeDraw, mRangeSS, mRangeMS;   // the transparent fragments' depth range
    // Per-frame configuration (from Settings and the viewport).
    binning::TileGrid mGrid;
    uint32_t mBounds = 0;          // TL_BOUNDS_*
    uint32_t mDepth = 1;
    uint32_t mDepthMode = 0;       // TL_DEPTHB_OFF / _MINMAX / _BITMASK
    bool mTransparentLists = false;   // a second list set for the transparent pass this frame
    bool mTransparentRange = false;   // ... culled (importance with depth bounds off: ranked) by the transparent fragments' depth range
    bool mTransparentRangeAllowed = true;
    bool mTransparentCellsAllowed = true;
    double mLastSaturatedShare = 0;   // share of the tiles saturated in the last frame read back
    bool mSaturationKnown = false;
    bool mTransparentRangeAlways = false;
    bool mTwoLevel = false;        // two-level culling this frame
    bool mRectCounts = false;      // exact per-tile counts from the rects this frame
    int mRectCountsMode = 0;          // -1 never, 0 where they pay, 1 always
    uint32_t mTwoLevelThreshold = TWO_LEVEL_THRESHOLD;
    uint32_t mGuardWords = 0, mCapacityLimit = 0;
    uint64_t mSyncKey = ~uint64_t(0);   // what the unbounded capacities were last synced for
    uint32_t mCoarseX = 1, mCoarseY = 1, mCoarseChunks = 1;
    // Two levels: mCoarse holds one entry per (coarse tile, light chunk); mCoarseTiles the joined
    // per-coarse-tile headers the fine tiles read (tile_coarse_headers.comp).
    gl::Buffer mCoarseTiles;
    size_t mCoarseTileBytes = 0;
    bool mUnbounded = false;
    bool mImportance = false;      // ordered mode only
    bool mImportanceDepth = false; //   ranked by the tile depth ranges with depth bounds off (transparent surfaces: their own set, by their range)
    bool mWarnedImportance = false;
    // GPU lists and scratch.
    ListSet mOpaque, mTransparent, mCoarse;
    gl::Buffer mLightRecords;      // ordered: per light uvec4(tile rect, view distance, radius)
    size_t mLightRecordBytes = 0;
    gl::Buffer mRectDiff;          // ordered, depth bounds off: per tile, the rects' 2D difference grid
    size_t mRectDiffBytes = 0;
    TileDepthBounds mTileDepth;    // per tile uvec4(zmin bits, zmax bits, mask, 0)
    gl::Buffer mTileDepthT;        // the same for the transparent fragments (transparentRange)
    size_t mTileDepthTBytes = 0;
    gl::Buffer mTransparentCells;  // per tile: the log-depth cells of its transparent fragments (log_cells.glsl)
    size_t mTransparentCellsBytes = 0;
    gl::Texture mRangeTex;         // RG32F (MS with MSAA): per sample (max d, -min d) of transparent fragments
    gl::Framebuffer mRangeFbo;     // mRangeTex + the opaque depth (read only)
    int mRangeW = 0, mRangeH = 0, mRangeSamples = 0;
    mutable binning::TileLists mTransparentListsCache;
    gl::ReadbackRing mReadback{std::string(name()) + ": stats readback"};
    bool mRendered = false;
    // tileLists() cache.
    mutable binning::TileLists mLists;
    mutable bool mListsValid = false;
};

}  // namespace tl
