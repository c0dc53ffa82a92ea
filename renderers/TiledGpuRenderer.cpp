// TiledGpuRenderer: see the header for what the two modes demonstrate. Frame:
//   collect finished stats readbacks -> depth pre-pass -> tile culling (compute: depth
//   bounds, coarse lists, clears, cull, scan/clamp; per list set) -> barrier -> tiled
//   shading (tiled_forward.frag, compact lists; transparent lists bound before the
//   transparent draws) -> copy headers into the readback ring + fence.
#include "TiledGpuRenderer.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "CpuBinner.h"
#include "gpu_shared.h"
#include "../shaders/tiled/tile_cull_shared.h"

namespace tl {

using namespace gpu;

namespace {

// Unbounded lists: first capacity guess (entries) before any readback, and its ceiling.
constexpr uint64_t INITIAL_CAPACITY_CAP = 4u << 20;   // 4 Mi entries = 16 MiB

uint32_t divUp(uint32_t a, uint32_t b) { return (a + b - 1) / b; }

}  // namespace

TiledGpuRenderer::TiledGpuRenderer(Mode mode)
    : mMode(mode),
      mShade("tiled forward (GPU lists)",
             {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "tiled/tiled_forward.frag"}},
             {{"TL_TILE_LAYOUT_TEX3D", "0"}}),
      mLightsProg("tile light records (rect, depth per light)", {{GL_COMPUTE_SHADER, "tiled/tile_lights.comp"}}),
      mCull(mode == Mode::Ordered ? "tile cull (ordered, one workgroup per tile)"
                                  : "tile cull (atomic, one thread per light)",
            {{GL_COMPUTE_SHADER, mode == Mode::Ordered ? "tiled/tile_cull.comp" : "tiled/tile_cull_atomic.comp"}}),
      mScan("tile list prefix sum (unbounded)", {{GL_COMPUTE_SHADER, "tiled/tile_scan.comp"}}),
      mClamp("tile counter clamp (atomic)", {{GL_COMPUTE_SHADER, "tiled/tile_clamp.comp"}}),
      mJoin("coarse tile headers (join the chunks)", {{GL_COMPUTE_SHADER, "tiled/tile_coarse_headers.comp"}}),
      mRectScan("tile counts from the light rects (2D prefix sum)", {{GL_COMPUTE_SHADER, "tiled/tile_rect_counts.comp"}}),
      mRangeDraw("transparent depth range (draw)",
                 {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "tiled/transparent_range.frag"}}),
      mRangeSS("transparent depth range per tile", {{GL_COMPUTE_SHADER, "tiled/tile_transparent_range.comp"}}, {{"TL_RANGE_MSAA", "0"}}),
      mRangeMS("transparent depth range per tile (MSAA)", {{GL_COMPUTE_SHADER, "tiled/tile_transparent_range.comp"}},
               {{"TL_RANGE_MSAA", "1"}}),
      mTileDepth(mode == Mode::Ordered ? "tiled-gpu" : "tiled-gpu-atomic") {
    mShade.build();
    if (mMode == Mode::Ordered) {
        mLightsProg.build();
        mJoin.build();
        mRectScan.build();
    }
    mCull.build();
    mScan.build();
    if (mMode == Mode::Atomic) mClamp.build();
    mRangeDraw.build();
    mRangeSS.build();
    mRangeMS.build();
    const std::string n = name();
    mOpaque.stats = gl::makeBuffer(n + ": cull stats (visible, total refs)", 16, nullptr, 0);
    mTransparent.stats = gl::makeBuffer(n + ": transparent cull stats", 16, nullptr, 0);
    mCoarse.stats = gl::makeBuffer(n + ": coarse cull stats", 16, nullptr, 0);
    // Always bound (slots 3, 7, 8 are declared by the cull shaders), so never left empty
    // (mTileDepth's buffer exists from its construction).
    mTileDepthT = gl::makeBuffer(n + ": transparent tile depth range", 16, nullptr, 0);
    mTileDepthTBytes = 16;
    // Benchmark hook: TILELAB_TRANSPARENT_RANGE=0 culls the transparent lists by the max bound only.
    if (const char* e = std::getenv("TILELAB_TRANSPARENT_RANGE")) mTransparentRangeAllowed = std::string(e) != "0";
    if (const char* e = std::getenv("TILELAB_TRANSPARENT_CELLS")) mTransparentCellsAllowed = std::string(e) != "0";
    mCoarse.headers = gl::makeBuffer(n + ": coarse tile headers", 16, nullptr, 0);
    mCoarse.headerBytes = 16;
    mCoarse.indices = gl::makeBuffer(n + ": coarse tile light indices", 16, nullptr, 0);
    mCoarse.indexBytes = 16;
    mCoarseTiles = gl::makeBuffer(n + ": coarse tile headers (joined chunks)", 16, nullptr, 0);
    mCoarseTileBytes = 16;
    // Benchmark hook: TILELAB_TWO_LEVEL_THRESHOLD=N (0 = always two levels, huge = never).
    if (const char* e = std::getenv("TILELAB_TWO_LEVEL_THRESHOLD")) mTwoLevelThreshold = uint32_t(std::strtoul(e, nullptr, 10));
    // Benchmark hook: TILELAB_RECT_COUNTS=0 counts by testing every candidate (the A/B baseline),
    // =1 always sums the light rects; unset: where that pays (configure()).
    if (const char* e = std::getenv("TILELAB_RECT_COUNTS")) mRectCountsMode = std::string(e) == "0" ? -1 : std::string(e) == "1" ? 1 : 0;
}

TiledGpuRenderer::~TiledGpuRenderer() = default;

bool TiledGpuRenderer::reloadShaders(bool force) {
    bool r = mPasses.reload(force);
    r |= mTileDepth.reload(force);
    gl::Program* programs[] = {&mShade, &mLightsProg, &mCull, &mScan, &mClamp, &mJoin, &mRectScan,
                               &mRangeDraw, &mRangeSS, &mRangeMS};
    for (gl::Program* p : programs) {
        if (p == &mClamp && mMode != Mode::Atomic) continue;
        if ((p == &mLightsProg || p == &mJoin || p == &mRectScan) && mMode != Mode::Ordered) continue;
        if (force) p->build();
        else r |= p->reloadIfChanged();
    }
    return force || r;
}

std::string TiledGpuRenderer::shaderErrors() const {
    std::string e = mPasses.errors() + mShade.lastError() + mCull.lastError() + mScan.lastError() +
                    mTileDepth.errors() + mRangeDraw.lastError() + mRangeSS.lastError() +
                    mRangeMS.lastError();
    if (mMode == Mode::Atomic) e += mClamp.lastError();
    else e += mLightsProg.lastError() + mJoin.lastError() + mRectScan.lastError();
    return e;
}

void TiledGpuRenderer::configureSet(ListSet& set, uint32_t tiles, uint64_t guess, bool unbounded, bool cursors,
                                    const std::string& what) {
    set.tiles = tiles;
    set.hasCursors = cursors;
    set.what = what;
    gl::growBuffer(set.headers, set.headerBytes, size_t(tiles) * sizeof(GpuTileHeader), (what + " headers").c_str());
    gl::growBuffer(set.counts, set.countBytes, size_t(tiles) * 4, (what + " counters").c_str());
    if (cursors) gl::growBuffer(set.cursors, set.cursorBytes, size_t(tiles) * 4, (what + " fill cursors").c_str());
    uint64_t entries;
    if (unbounded) {
        // No readback inside the frame: start from a guess, grow from the delayed total.
        entries = std::max<uint64_t>({guess, set.indexBytes / 4, uint64_t(set.wantCapacity) + set.wantCapacity / 4});
        entries = std::min<uint64_t>(entries, 0xffffffffu / 4);
    } else {
        entries = uint64_t(tiles) * mDepth;
    }
    gl::growBuffer(set.indices, set.indexBytes, size_t(entries + mGuardWords) * 4, (what + " light indices").c_str());
    set.capacity = uint32_t(std::min<uint64_t>(set.indexBytes / 4 - mGuardWords, 0xffffffffu));
    if (unbounded && mCapacityLimit) set.capacity = std::min(set.capacity, mCapacityLimit);
    if (mGuardWords) {   // test hook: a guard after the capacity, checked by guardIntact()
        const uint32_t g = GUARD_WORD;
        glClearNamedBufferSubData(set.indices.id(), GL_R32UI, GLintptr(set.capacity) * 4, GLsizeiptr(mGuardWords) * 4, GL_RED_INTEGER,
                                  GL_UNSIGNED_INT, &g);
    }
}

void TiledGpuRenderer::configure(FrameContext& ctx) {
    const Settings& s = ctx.settings;
    mGrid = binning::TileGrid::make(uint32_t(ctx.targets.width()), uint32_t(ctx.targets.height()), uint32_t(s.tileSize));
    mBounds = uint32_t(binning::parseBoundsMethod(s.bounds).value_or(binning::BoundsMethod::Sphere));
    auto policy = binning::parseOverflowPolicy(s.overflow).value_or(binning::OverflowPolicy::Drop);
    if (policy == binning::OverflowPolicy::Importance && mMode == Mode::Atomic) {
        if (!mWarnedImportance) {
            std::fprintf(stderr, "tilelab: %s: overflow=importance is not implemented by the atomic tiler; using drop\n", name());
            mWarnedImportance = true;
        }
        policy = binning::OverflowPolicy::Drop;
    }
    mUnbounded = policy == binning::OverflowPolicy::Unbounded;
    mImportance = policy == binning::OverflowPolicy::Importance;
    mDepth = uint32_t(std::max(1, s.tileDepth));
    mDepthMode = TileDepthBounds::parseMode(s.depthBounds);
    // Transparent lists of their own: with depth bounds (the opaque lists are then not valid for
    // them), or always when asked (tiled-deferred) and the range programs are there.
    const bool transparent = s.transparency && ctx.scene.hasTransparent();
    const bool rangeOk = mTransparentRangeAllowed && mRangeDraw.valid() &&
                         (ctx.targets.samples() > 1 ? mRangeMS.valid() : mRangeSS.valid());
    // Importance without depth bounds: this frame's tile depth ranges rank the lights (a light
    // reaching no surface of the tile scores 0), culling stays off. With transparent surfaces
    // drawn, they get lists of their own, ranked (not culled) by the transparent fragments'
    // range: the opaque depth says nothing about a banner in front of it. Without the range
    // programs the one set serves both and is not ranked by depth.
    const bool rankByDepth = mImportance && mMode == Mode::Ordered && mDepthMode == TL_DEPTHB_OFF;
    mTransparentRange = transparent && rangeOk && (mDepthMode != TL_DEPTHB_OFF || mTransparentRangeAlways || rankByDepth);
    mTransparentLists = mTransparentRange || (transparent && mDepthMode != TL_DEPTHB_OFF);
    mImportanceDepth = rankByDepth && (!transparent || mTransparentRange);
    mTwoLevel = mMode == Mode::Ordered && ctx.lightCount > mTwoLevelThreshold;
    // The light rects' exact counts pay for their difference grid and two scans where they save
    // work: unbounded lists (no count pass) and frames where nearly every tile saturates (each
    // fill stops at the depth). Measured on the H100 (docs/RESULTS.md, session 10), 100k lights:
    // the atrium (every tile saturated) 0.458 -> 0.224 ms with them; the landscape (54-58 % of
    // the tiles saturated) 0.367 -> 0.386 ms at 16 px, 0.270 -> 0.306 ms at 32 px; at 1M lights
    // (all saturated) both gain 1.6-2.8x; below ~2 % saturated they cost 0-15 %. So: with
    // unbounded lists, or when >= 90 % of the tiles saturated in the last frame read back.
    const bool countsPay = mUnbounded || !mSaturationKnown || mLastSaturatedShare >= 0.9;
    mRectCounts = mMode == Mode::Ordered && mDepthMode == TL_DEPTHB_OFF && mRectCountsMode >= 0 && (mRectCountsMode > 0 || countsPay);
    const uint32_t tiles = mGrid.tileCount();
    const std::string n = name();
    const bool cursors = mUnbounded && mMode == Mode::Atomic;
    const uint64_t guess = std::min<uint64_t>(uint64_t(tiles) * std::max<uint32_t>(ctx.lightCount, 1), INITIAL_CAPACITY_CAP);
    // A new light count, grid or culling set-up: the delayed totals say nothing about it yet, so
    // this frame's unbounded lists wait once for their own totals (syncCapacity).
    const uint64_t key = (uint64_t(ctx.lightCount) << 32) ^ (uint64_t(tiles) << 8) ^ (uint64_t(mBounds) << 5) ^
                         (uint64_t(mDepthMode) << 2) ^ (uint64_t(mTwoLevel) << 1) ^ uint64_t(mMode == Mode::Atomic) ^
                         (uint64_t(mTransparentLists) << 4) ^ (uint64_t(mUnbounded) << 7) ^ (uint64_t(mTransparentRange) << 6);
    if (key != mSyncKey) {
        mSyncKey = key;
        mOpaque.sync = mTransparent.sync = mCoarse.sync = true;
    }
    configureSet(mOpaque, tiles, guess, mUnbounded, cursors, n + ": tile");
    if (mTransparentLists) configureSet(mTransparent, tiles, guess, mUnbounded, cursors, n + ": transparent tile");
    if (mMode == Mode::Ordered)
        gl::growBuffer(mLightRecords, mLightRecordBytes, size_t(std::max<uint32_t>(ctx.lightCount, 1)) * 16, (n + ": light records").c_str());
    if (mRectCounts) gl::growBuffer(mRectDiff, mRectDiffBytes, size_t(tiles) * 4, (n + ": light rect difference grid").c_str());
    if (mTransparentRange)
        gl::growBuffer(mTileDepthT, mTileDepthTBytes, size_t(tiles) * 16, (n + ": transparent tile depth range").c_str());
    if (mTwoLevel) {
        mCoarseX = divUp(mGrid.tilesX, TL_COARSE_FACTOR);
        mCoarseY = divUp(mGrid.tilesY, TL_COARSE_FACTOR);
        const uint32_t coarse = mCoarseX * mCoarseY;
        mCoarseChunks = divUp(std::max<uint32_t>(ctx.lightCount, 1), TL_COARSE_CHUNK);
        // Most lights touch one or a few coarse tiles.
        const uint64_t cguess = std::min<uint64_t>(uint64_t(coarse) * ctx.lightCount,
                                                   std::max<uint64_t>(uint64_t(ctx.lightCount) * 4, 1u << 16));
        configureSet(mCoarse, coarse * mCoarseChunks, cguess, true, false, n + ": coarse entry");
        gl::growBuffer(mCoarseTiles, mCoarseTileBytes, size_t(coarse) * sizeof(GpuTileHeader), (n + ": coarse tile headers (joined chunks)").c_str());
    }
}

void TiledGpuRenderer::bindCullBuffers(GLuint program, uint32_t pass, const ListSet& set, uint32_t depthMode,
                                       uint32_t level) const {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, set.headers.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, set.indices.id());
    const bool transparentRange = &set == &mTransparent && mTransparentRange;
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_DEPTH, transparentRange ? mTileDepthT.id() : mTileDepth.buffer());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_CULL_STATS, set.stats.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_COUNTS, set.counts.id());
    if (set.cursors) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_CURSORS, set.cursors.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_COARSE_HEADERS, mCoarseTiles.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_COARSE_INDICES, mCoarse.indices.id());
    if (mLightRecords) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_LIGHT_RECORDS, mLightRecords.id());
    if (mRectDiff) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_RECT_COUNTS, mRectDiff.id());
    gl::setUniform(program, "uBounds", mBounds);
    gl::setUniform(program, "uDepth", mDepth);
    gl::setUniform(program, "uPass", pass);
    gl::setUniform(program, "uCapacity", set.capacity);
    gl::setUniform(program, "uDepthMode", depthMode);
    gl::setUniform(program, "uLevel", level);
    gl::setUniform(program, "uScanTiles", level == TL_LEVEL_COARSE ? mCoarseX * mCoarseY * mCoarseChunks : 0u);
    gl::setUniform(program, "uCoarseGrid", mCoarseX, mCoarseY);
    gl::setUniform(program, "uCoarseChunks", mCoarseChunks);
    // The opaque set's tiles (not the coarse entries), when this frame has the exact counts.
    const bool exact = mRectCounts && &set == &mOpaque && level != TL_LEVEL_COARSE && depthMode == TL_DEPTHB_OFF;
    gl::setUniform(program, "uRectCounts", exact ? 1u : 0u);
    // (the transparent set ranks only when its own depth mode is off: importance without depth
    // bounds, not tiled-deferred's, which culls by the range)
    const bool importanceDepth = mImportanceDepth && (&set == &mOpaque || &set == &mTransparent) && level != TL_LEVEL_COARSE &&
                                 depthMode == TL_DEPTHB_OFF;
    gl::setUniform(program, "uImportanceDepth", importanceDepth ? 1u : 0u);
    glUseProgram(program);
}

void TiledGpuRenderer::scanTiles(const ListSet& set, uint32_t level) {
    gl::DebugGroup g("prefix sum over tiles");
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    bindCullBuffers(mScan.id(), TL_PASS_COUNT, set, TL_DEPTHB_OFF, level);
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

// Unbounded lists, after the scan: on the first frame of a configuration, read the scan's total
// (one wait on the GPU) and, when the list would not fit, grow it and scan again, so the fill
// never overflows the first guess. Later frames grow ahead from the delayed readback alone. An
// overflow is never wrong (those tiles keep what fits, and tiled-deferred tests all lights there)
// but can make a frame very slow: 1M lights on the first frames would test every light per pixel.
void TiledGpuRenderer::syncCapacity(ListSet& set, uint32_t level) {
    if (!set.sync) return;
    set.sync = false;
    const uint32_t total = gl::readScanTotal(set.stats.id());
    set.wantCapacity = std::max(set.wantCapacity, total);
    if (total <= set.capacity || (mCapacityLimit && set.capacity >= mCapacityLimit)) return;
    gl::DebugGroup g("grow the lists to this frame's total, scan again");
    configureSet(set, set.tiles, uint64_t(total) + total / 4, true, set.hasCursors, set.what);
    scanTiles(set, level);
}

void TiledGpuRenderer::depthBounds(FrameContext& ctx, GLuint depthTexture) {
    mTileDepth.run(ctx, mGrid, mDepthMode, depthTexture);
}

uint32_t TiledGpuRenderer::transparentDepthMode() const {
    if (!mTransparentRange) return TL_DEPTHB_MAX_ONLY;
    // Importance with depth bounds off: the range ranks the transparent lists (uImportanceDepth)
    // and culling stays off, as for the opaque lists. (tiled-deferred's transparent lists always
    // cull by the range.)
    if (mImportanceDepth && mDepthMode == TL_DEPTHB_OFF && !mTransparentRangeAlways) return TL_DEPTHB_OFF;
    return mTransparentCellsAllowed ? TL_DEPTHB_BITMASK : TL_DEPTHB_MINMAX;
}

// The transparent fragments' view-distance range per tile (see the header): the transparent
// draws into mRangeTex under the opaque depth test, then one workgroup per tile reduces it.
void TiledGpuRenderer::transparentRange(FrameContext& ctx, GLuint depthTexture) {
    gl::DebugGroup g("transparent depth range (transparent draws, then per tile)");
    const int w = ctx.targets.width(), h = ctx.targets.height(), samples = ctx.targets.samples();
    const std::string n = name();
    if (!mRangeTex || w != mRangeW || h != mRangeH || samples != mRangeSamples) {
        mRangeTex = gl::makeTexture(samples > 1 ? GL_TEXTURE_2D_MULTISAMPLE : GL_TEXTURE_2D,
                                    n + ": transparent depth range (max d, -min d)");
        if (samples > 1) glTextureStorage2DMultisample(mRangeTex.id(), samples, GL_RG32F, w, h, GL_TRUE);
        else glTextureStorage2D(mRangeTex.id(), 1, GL_RG32F, w, h);
        if (!mRangeFbo) mRangeFbo = gl::makeFramebuffer(n + ": transparent depth range FBO (range + opaque depth)");
        glNamedFramebufferTexture(mRangeFbo.id(), GL_COLOR_ATTACHMENT0, mRangeTex.id(), 0);
        mRangeW = w, mRangeH = h, mRangeSamples = samples;
    }
    // (attached every frame: a depth texture recreated under the same name stays right)
    glNamedFramebufferTexture(mRangeFbo.id(), GL_DEPTH_ATTACHMENT, depthTexture ? depthTexture : ctx.targets.hdrDepth(), 0);
    // The tiles' log-depth cells, marked by the draws below.
    gl::growBuffer(mTransparentCells, mTransparentCellsBytes, size_t(mGrid.tileCount()) * 4, (n + ": transparent depth cells").c_str());
    gl::clearBufferWords(mTransparentCells.id(), size_t(mGrid.tileCount()) * 4);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TRANSPARENT_CELLS, mTransparentCells.id());
    glBindFramebuffer(GL_FRAMEBUFFER, mRangeFbo.id());
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);   // (the clear and the draws need it)
    const float cleared[4] = {-1e38f, -1e38f, 0.0f, 0.0f};   // (the reduce skips it)
    glClearNamedFramebufferfv(mRangeFbo.id(), GL_COLOR, 0, cleared);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);   // (the shading pass: LESS; a superset)
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendEquation(GL_MAX);
    // The cells' interval: the view distances of the transparent geometry's bounding box.
    const Aabb& tb = ctx.scene.transparentBounds();
    float dLo = 3.0e38f, dHi = 0.0f;
    for (int c = 0; c < 8; ++c) {
        const glm::vec3 p((c & 1) ? tb.max.x : tb.min.x, (c & 2) ? tb.max.y : tb.min.y, (c & 4) ? tb.max.z : tb.min.z);
        const float d = -(ctx.view * glm::vec4(p, 1.0f)).z;
        dLo = std::min(dLo, d), dHi = std::max(dHi, d);
    }
    // (the box's corners bound its points' view distance; a box reaching behind the eye: from
    // a small fraction of the far end; never an empty or inverted interval)
    dHi = std::max(dHi, 1e-3f);
    dLo = std::clamp(dLo, dHi * 1e-4f, dHi * 0.999f);
    glProgramUniform2f(mRangeDraw.id(), TL_LOC_CELL_RANGE, dLo, dHi);
    mRangeDraw.use();
    ctx.scene.draw(DrawClass::Transparent, ctx.eye);
    glBlendEquation(GL_FUNC_ADD);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    // Back to the frame's target (tiled-gpu shades into it next; tiled-deferred binds its own
    // FBOs after the culling): no glGet of the old binding, a sync on threaded drivers.
    glBindFramebuffer(GL_FRAMEBUFFER, ctx.targets.hdrFbo());
    const gl::Program& p = samples > 1 ? mRangeMS : mRangeSS;
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);   // (the draws' cell marks, for the reduce)
    glProgramUniform2f(p.id(), TL_LOC_CELL_RANGE, dLo, dHi);
    glBindTextureUnit(TL_TEX_DEPTH, mRangeTex.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_DEPTH, mTileDepthT.id());
    p.use();
    glDispatchCompute(mGrid.tilesX, mGrid.tilesY, 1);
    glBindTextureUnit(TL_TEX_DEPTH, 0);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

void TiledGpuRenderer::buildCoarse() {
    gl::DebugGroup g("coarse lists (two levels: count, scan, fill)");
    const GLuint p = mCull.id();
    {
        gl::DebugGroup c("cull: coarse count");
        bindCullBuffers(p, TL_PASS_COUNT, mCoarse, TL_DEPTHB_OFF, TL_LEVEL_COARSE);
        glDispatchCompute(mCoarseX * mCoarseY, mCoarseChunks, 1);
    }
    scanTiles(mCoarse, TL_LEVEL_COARSE);
    syncCapacity(mCoarse, TL_LEVEL_COARSE);
    {
        gl::DebugGroup c("cull: coarse fill");
        bindCullBuffers(p, TL_PASS_FILL, mCoarse, TL_DEPTHB_OFF, TL_LEVEL_COARSE);
        glDispatchCompute(mCoarseX * mCoarseY, mCoarseChunks, 1);
    }
    {
        gl::DebugGroup c("coarse tile headers (join the chunks)");
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        bindCullBuffers(mJoin.id(), TL_PASS_COUNT, mCoarse, TL_DEPTHB_OFF, TL_LEVEL_COARSE);
        glDispatchCompute(divUp(mCoarseX * mCoarseY, 64), 1, 1);
    }
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

// Depth bounds off: every tile's exact count from the light rects tile_lights.comp added to the
// difference grid — a prefix sum along the rows, then along the columns into mOpaque.counts.
void TiledGpuRenderer::rectCounts() {
    gl::DebugGroup g("tile counts from the light rects (2D prefix sum)");
    bindCullBuffers(mRectScan.id(), TL_PASS_COUNT, mOpaque, TL_DEPTHB_OFF, TL_LEVEL_ONE);
    gl::setUniform(mRectScan.id(), "uRectAxis", 0u);
    glDispatchCompute(mGrid.tilesY, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    gl::setUniform(mRectScan.id(), "uRectAxis", 1u);
    glDispatchCompute(mGrid.tilesX, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

void TiledGpuRenderer::cullOrderedSet(ListSet& set, uint32_t depthMode, uint32_t level) {
    const GLuint p = mCull.id();
    if (!mUnbounded) {
        gl::DebugGroup g(mImportance ? "cull: ordered lists, importance" : "cull: ordered lists, drop");
        bindCullBuffers(p, mImportance ? TL_PASS_IMPORTANCE : TL_PASS_DROP, set, depthMode, level);
        glDispatchCompute(mGrid.tilesX, mGrid.tilesY, 1);
        return;
    }
    if (!(mRectCounts && &set == &mOpaque)) {   // else rectCounts() wrote the counts
        gl::DebugGroup g("cull: ordered count");
        bindCullBuffers(p, TL_PASS_COUNT, set, depthMode, level);
        glDispatchCompute(mGrid.tilesX, mGrid.tilesY, 1);
    }
    scanTiles(set, level);
    syncCapacity(set, level);
    {
        gl::DebugGroup g("cull: ordered fill");
        bindCullBuffers(p, TL_PASS_FILL, set, depthMode, level);
        glDispatchCompute(mGrid.tilesX, mGrid.tilesY, 1);
    }
}

void TiledGpuRenderer::cullOrdered(FrameContext& ctx) {
    {
        gl::DebugGroup g(mRectCounts ? "light records (rect, depth per light; rects into the difference grid)"
                                     : "light records (rect, depth per light)");
        if (mRectCounts) gl::clearBufferWords(mRectDiff.id(), size_t(mGrid.tileCount()) * 4);
        // Binds the opaque set: the visible-light count goes to its stats.
        bindCullBuffers(mLightsProg.id(), TL_PASS_DROP, mOpaque, mDepthMode, TL_LEVEL_ONE);
        glDispatchCompute(divUp(std::max<uint32_t>(ctx.lightCount, 1), TL_LIGHTS_GROUP_SIZE), 1, 1);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    }
    if (mRectCounts) rectCounts();
    const uint32_t level = mTwoLevel ? TL_LEVEL_FINE : TL_LEVEL_ONE;
    if (mTwoLevel) buildCoarse();
    ctx.timers.tilingFine.begin(ctx.frameIndex);
    {
        gl::DebugGroup g("opaque lists");
        cullOrderedSet(mOpaque, mDepthMode, level);
    }
    if (mTransparentLists) {
        gl::DebugGroup g(mTransparentRange ? "transparent lists (the transparent fragments' depth range)"
                                           : "transparent lists (max depth bound only)");
        cullOrderedSet(mTransparent, transparentDepthMode(), level);
    }
    ctx.timers.tilingFine.end();
}

void TiledGpuRenderer::cullAtomic(FrameContext& ctx, ListSet& set, uint32_t depthMode) {
    const GLuint p = mCull.id();
    const uint32_t tiles = mGrid.tileCount();
    const uint32_t groups = divUp(ctx.lightCount, TL_ATOMIC_GROUP_SIZE);
    {
        gl::DebugGroup g("clear tile counters");
        gl::clearBufferWords(set.counts.id(), size_t(tiles) * 4);
        if (mUnbounded) gl::clearBufferWords(set.cursors.id(), size_t(tiles) * 4);
    }
    if (!mUnbounded) {
        {
            gl::DebugGroup g("cull: atomic append, drop");
            bindCullBuffers(p, TL_PASS_DROP, set, depthMode, TL_LEVEL_ONE);
            glDispatchCompute(groups, 1, 1);
        }
        gl::DebugGroup g("clamp counters into headers");
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        bindCullBuffers(mClamp.id(), TL_PASS_DROP, set, depthMode, TL_LEVEL_ONE);
        glDispatchCompute(divUp(tiles, TL_CLAMP_GROUP_SIZE), 1, 1);
        return;
    }
    {
        gl::DebugGroup g("cull: atomic count");
        bindCullBuffers(p, TL_PASS_COUNT, set, depthMode, TL_LEVEL_ONE);
        glDispatchCompute(groups, 1, 1);
    }
    scanTiles(set, TL_LEVEL_ONE);
    syncCapacity(set, TL_LEVEL_ONE);
    {
        gl::DebugGroup g("cull: atomic fill");
        bindCullBuffers(p, TL_PASS_FILL, set, depthMode, TL_LEVEL_ONE);
        glDispatchCompute(groups, 1, 1);
    }
}

void TiledGpuRenderer::cull(FrameContext& ctx, GLuint depthTexture) {
    gl::DebugGroup g("tile culling (compute)");
    glBindBufferBase(GL_UNIFORM_BUFFER, TL_UBO_FRAME, ctx.frameUbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_LIGHTS, ctx.lightSsbo);
    ctx.timers.tiling.begin(ctx.frameIndex);
    for (ListSet* s : {&mOpaque, &mTransparent, &mCoarse}) gl::clearBufferWords(s->stats.id(), 16);
    bool ok = mCull.valid() && mScan.valid() &&
              (mMode == Mode::Ordered ? mLightsProg.valid() && mJoin.valid() && mRectScan.valid() : mClamp.valid());
    if (ok) {
        // The depth pre-pass has run: reduce its depth buffer per tile.
        if (mDepthMode != TL_DEPTHB_OFF) depthBounds(ctx, depthTexture);
        else if (mImportanceDepth) mTileDepth.run(ctx, mGrid, TL_DEPTHB_MINMAX, depthTexture);
        if (mTransparentRange) transparentRange(ctx, depthTexture);
        if (mMode == Mode::Ordered) {
            cullOrdered(ctx);
        } else {
            {
                gl::DebugGroup o("opaque lists");
                cullAtomic(ctx, mOpaque, mDepthMode);
            }
            if (mTransparentLists) {
                gl::DebugGroup t(mTransparentRange ? "transparent lists (the transparent fragments' depth range)"
                                                   : "transparent lists (max depth bound only)");
                cullAtomic(ctx, mTransparent, transparentDepthMode());
            }
        }
    } else {
        // No good program yet: empty lists rather than stale or undefined ones.
        gl::clearBufferWords(mOpaque.headers.id(), size_t(mGrid.tileCount()) * sizeof(GpuTileHeader));
        if (mTransparentLists) gl::clearBufferWords(mTransparent.headers.id(), size_t(mGrid.tileCount()) * sizeof(GpuTileHeader));
    }
    ctx.timers.tiling.end();
    // The fragment pass reads the lists; the readback copy and tileLists() read the buffers.
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    glUseProgram(0);
}

void TiledGpuRenderer::queueReadback() {
    gl::DebugGroup g("copy tile headers for stats readback");
    const uint32_t tiles = mGrid.tileCount();
    const GLuint buf = mReadback.begin(READBACK_STATS + size_t(tiles) * sizeof(GpuTileHeader), {tiles, mDepth, mUnbounded ? 1u : 0u, 0});
    glCopyNamedBufferSubData(mOpaque.stats.id(), buf, 0, 0, 16);
    glCopyNamedBufferSubData(mCoarse.stats.id(), buf, 0, 16, 16);
    glCopyNamedBufferSubData(mTransparent.stats.id(), buf, 0, 32, 16);
    glCopyNamedBufferSubData(mOpaque.headers.id(), buf, 0, READBACK_STATS, GLsizeiptr(tiles * sizeof(GpuTileHeader)));
    mReadback.end();
}

void TiledGpuRenderer::collectReadback(FrameContext& ctx) {
    // Oldest first; stops at the first copy the GPU has not finished (never waits).
    mReadback.collect([&](const std::vector<uint32_t>& w, const gl::ReadbackRing::Tags& tag) {
        const uint32_t tiles = tag[0], depth = tag[1];
        const bool unbounded = tag[2] != 0;
        const uint32_t* h = w.data() + READBACK_STATS / 4;   // uvec4 per tile
        uint64_t sum = 0, dropped = 0;
        uint32_t maxCount = 0, saturated = 0;
        for (uint32_t t = 0; t < tiles; ++t) {
            const uint32_t count = h[4 * t + 1];
            sum += count;
            dropped += h[4 * t + 2];
            maxCount = std::max(maxCount, count);
            if (!unbounded && count >= depth) ++saturated;
        }
        ctx.stats.visibleLights = double(w[0]);
        ctx.stats.maxTileLights = double(maxCount);
        ctx.stats.meanTileLights = tiles ? double(sum) / tiles : 0.0;
        ctx.stats.saturatedTiles = double(saturated);
        ctx.stats.droppedRefs = double(dropped);
        mLastSaturatedShare = unbounded || tiles == 0 ? 0.0 : double(saturated) / tiles;
        mSaturationKnown = true;
        // Totals (unclamped) written by the scans: capacity growth of each unbounded set.
        mCoarse.wantCapacity = std::max(mCoarse.wantCapacity, w[4 + 1]);
        if (unbounded) {
            mOpaque.wantCapacity = std::max(mOpaque.wantCapacity, w[1]);
            mTransparent.wantCapacity = std::max(mTransparent.wantCapacity, w[8 + 1]);
        }
    });
}

void TiledGpuRenderer::render(FrameContext& ctx) {
    gl::DebugGroup g(name());
    mListsValid = false;
    configure(ctx);
    collectReadback(ctx);
    beginScenePasses(ctx);
    mPasses.depthPrepass(ctx);   // depth only: the depth bounds read it
    cull(ctx);
    size_t bytes = mOpaque.headerBytes + mOpaque.indexBytes;
    if (mTransparentLists) bytes += mTransparent.headerBytes + mTransparent.indexBytes;
    if (mTwoLevel) bytes += mCoarse.headerBytes + mCoarse.indexBytes + mCoarse.countBytes + mCoarseTileBytes;
    if (mDepthMode != TL_DEPTHB_OFF || mImportanceDepth) bytes += mTileDepth.bytes();
    if (mTransparentRange) bytes += mTileDepthTBytes + mTransparentCellsBytes + size_t(mRangeW) * mRangeH * std::max(mRangeSamples, 1) * 8;
    ctx.stats.tileMemoryBytes = double(bytes);
    // The culling passes rebound the frame block and lights; shading needs them and the lists.
    glBindBufferBase(GL_UNIFORM_BUFFER, TL_UBO_FRAME, ctx.frameUbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_LIGHTS, ctx.lightSsbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mOpaque.headers.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mOpaque.indices.id());
    std::function<void()> transparent;
    if (mTransparentLists) {
        transparent = [this] {
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mTransparent.headers.id());
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mTransparent.indices.id());
        };
    }
    mPasses.shade(ctx, mShade, transparent);
    queueReadback();
    mRendered = true;
}

void TiledGpuRenderer::cullOnly(FrameContext& ctx, GLuint depthTexture) {
    gl::DebugGroup g("culling only (no shading)");
    mListsValid = false;
    configure(ctx);
    collectReadback(ctx);
    cull(ctx, depthTexture);
    queueReadback();
    mRendered = true;
}

bool TiledGpuRenderer::guardIntact() const {
    if (!mGuardWords) return true;
    std::vector<const ListSet*> sets{&mOpaque};
    if (mTransparentLists) sets.push_back(&mTransparent);
    if (mTwoLevel) sets.push_back(&mCoarse);
    std::vector<uint32_t> g(mGuardWords);
    for (const ListSet* s : sets) {
        glGetNamedBufferSubData(s->indices.id(), GLintptr(s->capacity) * 4, GLsizeiptr(g.size() * 4), g.data());
        for (uint32_t w : g)
            if (w != GUARD_WORD) return false;
    }
    return true;
}

uint32_t TiledGpuRenderer::coarseOverflowTiles() const {
    if (!mRendered || !mTwoLevel) return 0;
    std::vector<glm::uvec4> h(size_t(mCoarseX) * mCoarseY);
    glGetNamedBufferSubData(mCoarseTiles.id(), 0, GLsizeiptr(h.size() * 16), h.data());
    return uint32_t(std::count_if(h.begin(), h.end(), [](const glm::uvec4& x) { return x.z != 0; }));
}

std::vector<glm::vec2> TiledGpuRenderer::tileDepthBounds() const {
    if (!mRendered || mDepthMode == TL_DEPTHB_OFF) return {};
    return mTileDepth.read(mGrid.tileCount());
}

std::vector<glm::vec2> TiledGpuRenderer::importanceTileDepth() const {
    if (!mRendered || !mImportanceDepth || mDepthMode != TL_DEPTHB_OFF) return {};
    return mTileDepth.read(mGrid.tileCount());
}

void TiledGpuRenderer::readLists(const ListSet& set, binning::TileLists& l) const {
    // Synchronous: glGetNamedBufferSubData waits for the culling passes to finish.
    const uint32_t tiles = mGrid.tileCount();
    glm::uvec4 stats(0);
    glGetNamedBufferSubData(set.stats.id(), 0, 16, &stats);
    l.grid = mGrid;
    l.depth = mDepth;
    l.policy = mUnbounded ? binning::OverflowPolicy::Unbounded
               : mImportance ? binning::OverflowPolicy::Importance : binning::OverflowPolicy::Drop;
    gl::readListHeaders(set.headers.id(), set.indices.id(), set.indexBytes, tiles, l.offset, l.count, l.dropped, l.indices);
    l.visibleLights = stats.x;
}

const binning::TileLists* TiledGpuRenderer::tileLists() const {
    if (!mRendered) return nullptr;
    if (mListsValid) return &mLists;
    readLists(mOpaque, mLists);
    mListsValid = true;
    return &mLists;
}

const binning::TileLists* TiledGpuRenderer::transparentTileLists() const {
    if (!mRendered || !mTransparentLists) return nullptr;
    readLists(mTransparent, mTransparentListsCache);
    return &mTransparentListsCache;
}

}  // namespace tl
