// TiledGpuRenderer (--renderer tiled-gpu, tiled-gpu-atomic): tiled forward shading with
// the tile light lists built on the GPU by compute shaders — the thesis's chapter 8 and
// its proposed fixes. Shares the shading pass and the compact list layout (per tile
// (offset, count, dropped) headers + one flat index list) with tiled-cpu, so the
// fragment shader is the same tiled_forward.frag; differs from tiled-cpu only in who
// builds the lists, and the two modes differ in how:
//
//   tiled-gpu (Mode::Ordered, shaders/tiled/tile_cull.comp)
//     one workgroup per tile, lights in batches staged through shared memory, a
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

private:
    struct Readback {              // one ring slot: [stats uvec4][headers of `tiles` tiles]
        gl::Buffer buffer;
        size_t bytes = 0;
        GLsync fence = nullptr;
        uint32_t tiles = 0, depth = 0;
        bool unbounded = false;
    };
    static constexpr int READBACK_RING = 4;

    void configure(FrameContext& ctx);
    void cull(FrameContext& ctx);
    void cullOrdered(FrameContext& ctx);
    void cullAtomic(FrameContext& ctx);
    void scanTiles();
    void queueReadback();
    void collectReadback(FrameContext& ctx);
    void bindCullBuffers(GLuint program, uint32_t pass) const;

    Mode mMode;
    ScenePasses mPasses;
    gl::Program mShade, mCull, mScan, mClamp;
    // Per-frame configuration (from Settings and the viewport).
    binning::TileGrid mGrid;
    uint32_t mBounds = 0;          // TL_BOUNDS_*
    uint32_t mDepth = 1;
    bool mUnbounded = false;
    bool mImportance = false;      // ordered mode only
    bool mWarnedImportance = false;
    // GPU lists and scratch.
    gl::Buffer mHeaders, mIndices, mCounts, mCursors, mStats;
    size_t mHeaderBytes = 0, mIndexBytes = 0, mCountBytes = 0, mCursorBytes = 0;
    uint32_t mCapacity = 0;        // index list capacity in entries (unbounded)
    uint32_t mWantCapacity = 0;    // from the readback: the largest total seen
    std::array<Readback, READBACK_RING> mRing;
    int mRingNext = 0;
    bool mRendered = false;
    // tileLists() cache.
    mutable binning::TileLists mLists;
    mutable bool mListsValid = false;
};

}  // namespace tl
