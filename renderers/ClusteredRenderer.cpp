// ClusteredRenderer: see the header. Frame:
//   collect finished stats readbacks -> depth pre-pass -> occupancy (compute over the depth
//   samples, + cluster_mark.frag over the transparent draws) -> light assignment (GPU: count,
//   scan, fill | CPU: occupancy readback, binClusters, upload) -> per-tile summary -> clustered
//   shading (opaque, transparent) -> copy summaries into the readback ring + fence.
#include "ClusteredRenderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "gpu_shared.h"
#include "../shaders/shared/cluster_shared.h"
#include "light_bounds.h"
#include "../shaders/tiled/tile_cull_shared.h"

namespace tl {

using namespace gpu;
using Clock = std::chrono::steady_clock;

namespace {

constexpr uint64_t INITIAL_CAPACITY = 1u << 20;   // index entries before the first readback

uint32_t divUp(uint32_t a, uint32_t b) { return (a + b - 1) / b; }

}  // namespace

ClusteredRenderer::ClusteredRenderer()
    : mShade("clustered forward", {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "clustered/clustered_forward.frag"}}),
      mOccSS("cluster occupancy", {{GL_COMPUTE_SHADER, "clustered/cluster_occupancy.comp"}}, {{"TL_DEPTH_MSAA", "0"}}),
      mOccMS("cluster occupancy (MSAA)", {{GL_COMPUTE_SHADER, "clustered/cluster_occupancy.comp"}}, {{"TL_DEPTH_MSAA", "1"}}),
      mMark("cluster occupancy of transparent surfaces",
            {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "clustered/cluster_mark.frag"}}),
      mLightsProg("cluster light records (tile rect + slice range per light)", {{GL_COMPUTE_SHADER, "clustered/cluster_lights.comp"}}),
      mCull("cluster light assignment (one workgroup per tile)", {{GL_COMPUTE_SHADER, "clustered/cluster_cull.comp"}}),
      mScan("cluster list prefix sum", {{GL_COMPUTE_SHADER, "tiled/tile_scan.comp"}}),
      mSummaryProg("cluster per-tile summary", {{GL_COMPUTE_SHADER, "clustered/cluster_summary.comp"}}),
      mJoin("cluster coarse tile headers (join the chunks)", {{GL_COMPUTE_SHADER, "tiled/tile_coarse_headers.comp"}}) {
    for (gl::Program* p : {&mShade, &mOccSS, &mOccMS, &mMark, &mLightsProg, &mCull, &mScan, &mSummaryProg, &mJoin}) p->build();
    mStats = gl::makeBuffer("clustered: cull stats (visible, total refs, coarse refs)", 16, nullptr, 0);
    mCoarseStats = gl::makeBuffer("clustered: coarse cull stats (visible, coarse refs)", 16, nullptr, 0);
    // Benchmark hook: TILELAB_TWO_LEVEL_THRESHOLD=N (0 = always two levels, huge = never).
    if (const char* e = std::getenv("TILELAB_TWO_LEVEL_THRESHOLD")) mTwoLevelThreshold = uint32_t(std::strtoul(e, nullptr, 10));
}

bool ClusteredRenderer::reloadShaders(bool force) {
    bool r = mPasses.reload(force);
    for (gl::Program* p : {&mShade, &mOccSS, &mOccMS, &mMark, &mLightsProg, &mCull, &mScan, &mSummaryProg, &mJoin}) {
        if (force) p->build();
        else r |= p->reloadIfChanged();
    }
    return force || r;
}

std::string ClusteredRenderer::shaderErrors() const {
    std::string e = mPasses.errors();
    for (const gl::Program* p : {&mShade, &mOccSS, &mOccMS, &mMark, &mLightsProg, &mCull, &mScan, &mSummaryProg, &mJoin})
        e += p->lastError();
    return e;
}

void ClusteredRenderer::configure(FrameContext& ctx) {
    const Settings& s = ctx.settings;
    binning::TileGrid tiles = binning::TileGrid::make(uint32_t(ctx.targets.width()), uint32_t(ctx.targets.height()), uint32_t(s.tileSize));
    glm::vec2 nf = tl_projNearFar(ctx.proj);
    mGrid = binning::ClusterGrid::make(tiles, uint32_t(s.clusterSlices), nf.x, nf.y, s.clusterNear);
    mBounds = uint32_t(binning::parseBoundsMethod(s.bounds).value_or(binning::BoundsMethod::Sphere));
    mPolicy = binning::parseOverflowPolicy(s.overflow).value_or(binning::OverflowPolicy::Drop);
    mDepth = uint32_t(std::max(1, s.tileDepth));
    mCpu = s.clusterBuilder == "cpu";
    mBudgetEntries = uint64_t(s.tileMemoryBudgetMb) * (1u << 20) / 4;
    const uint32_t t = tiles.tileCount(), c = mGrid.clusterCount();
    gl::growBuffer(mSlices, mSliceBytes, (TL_MAX_CLUSTER_SLICES + 1) * 4, "clustered: slice boundaries");
    if (mGrid.boundary != mUploadedBoundary) {   // changes only with slices, near or far
        glNamedBufferSubData(mSlices.id(), 0, GLsizeiptr(mGrid.boundary.size() * 4), mGrid.boundary.data());
        mUploadedBoundary = mGrid.boundary;
    }
    gl::growBuffer(mOccupancy, mOccBytes, size_t(t) * 8, "clustered: occupancy (slice bits per tile)");
    gl::growBuffer(mHeaders, mHeaderBytes, size_t(c) * sizeof(GpuTileHeader), "clustered: cluster headers");
    gl::growBuffer(mCounts, mCountBytes, size_t(c) * 4, "clustered: cluster counts");
    gl::growBuffer(mSummary, mSummaryBytes, size_t(t) * 16, "clustered: per-tile summary");
    if (!mCpu) gl::growBuffer(mLightRecords, mRecordBytes, size_t(std::max<uint32_t>(ctx.lightCount, 1)) * 16, "clustered: light records");
    const uint64_t firstGuess = mInitialCapacity ? mInitialCapacity : INITIAL_CAPACITY;
    uint64_t want = std::max<uint64_t>({firstGuess, mIndexBytes / 4, uint64_t(mWantCapacity) + mWantCapacity / 4});
    want = std::min<uint64_t>({want, mBudgetEntries, 0xffffffffu / 4});
    gl::growBuffer(mIndices, mIndexBytes, size_t(want) * 4, "clustered: cluster light indices");
    mCapacity = uint32_t(std::min<uint64_t>(mIndexBytes / 4, mBudgetEntries));
    mTwoLevel = !mCpu && ctx.lightCount > mTwoLevelThreshold;
    const uint64_t key = (uint64_t(ctx.lightCount) << 32) ^ (uint64_t(c) << 6) ^ (uint64_t(mBounds) << 3) ^
                         (uint64_t(mPolicy) << 1) ^ uint64_t(mTwoLevel) ^ (uint64_t(mDepth) << 20);
    if (key != mSyncKey) {
        mSyncKey = key;
        mSyncFine = mSyncCoarse = true;
    }
    if (mTwoLevel) {
        mCoarseX = divUp(tiles.tilesX, TL_COARSE_FACTOR);
        mCoarseY = divUp(tiles.tilesY, TL_COARSE_FACTOR);
        const uint32_t coarse = mCoarseX * mCoarseY;
        mCoarseChunks = divUp(std::max<uint32_t>(ctx.lightCount, 1), TL_COARSE_CHUNK);
        const size_t entries = size_t(coarse) * mCoarseChunks;
        gl::growBuffer(mCoarseHeaders, mCoarseHeaderBytes, entries * sizeof(GpuTileHeader), "clustered: coarse entry headers");
        gl::growBuffer(mCoarseCounts, mCoarseCountBytes, entries * 4, "clustered: coarse entry counts");
        gl::growBuffer(mCoarseTiles, mCoarseTileBytes, size_t(coarse) * sizeof(GpuTileHeader), "clustered: coarse tile headers (joined chunks)");
        // Most lights meet one or a few coarse tiles; then grown from the delayed readback.
        const uint64_t coarseGuess = mInitialCapacity ? mInitialCapacity : std::max<uint64_t>(uint64_t(ctx.lightCount) * 4, 1u << 16);
        uint64_t cwant = std::max<uint64_t>({coarseGuess, mCoarseIndexBytes / 4, uint64_t(mWantCoarse) + mWantCoarse / 4});
        cwant = std::min<uint64_t>({cwant, uint64_t(coarse) * ctx.lightCount, mBudgetEntries, 0xffffffffu / 4});
        gl::growBuffer(mCoarseIndices, mCoarseIndexBytes, size_t(std::max<uint64_t>(cwant, 1)) * 4, "clustered: coarse tile light indices");
        mCoarseCapacity = uint32_t(std::min<uint64_t>(mCoarseIndexBytes / 4, mBudgetEntries));
    }
}

void ClusteredRenderer::bindCompute(GLuint program, uint32_t pass, uint32_t level) const {
    const bool coarse = level == TL_LEVEL_COARSE;   // the coarse lists take the list slots
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, coarse ? mCoarseHeaders.id() : mHeaders.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, coarse ? mCoarseIndices.id() : mIndices.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_CULL_STATS, coarse ? mCoarseStats.id() : mStats.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_COUNTS, coarse ? mCoarseCounts.id() : mCounts.id());
    if (mTwoLevel) {
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_COARSE_HEADERS, mCoarseTiles.id());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_COARSE_INDICES, mCoarseIndices.id());
    }
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_CLUSTER_SLICES, mSlices.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_CLUSTER_OCCUPANCY, mOccupancy.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_CLUSTER_SUMMARY, mSummary.id());
    if (mLightRecords) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_CLUSTER_LIGHTS, mLightRecords.id());
    gl::setUniform(program, "uBounds", mBounds);
    gl::setUniform(program, "uDepth", mDepth);
    gl::setUniform(program, "uPass", pass);
    gl::setUniform(program, "uCapacity", coarse ? mCoarseCapacity : mCapacity);
    gl::setUniform(program, "uSlices", mGrid.slices);
    gl::setUniform(program, "uLevel", level);
    gl::setUniform(program, "uCoarseGrid", mCoarseX, mCoarseY);
    gl::setUniform(program, "uCoarseChunks", mCoarseChunks);
    gl::setUniform(program, "uScanTiles", coarse ? mCoarseX * mCoarseY * mCoarseChunks : mGrid.clusterCount());
    gl::setUniform(program, "uScanLimit", !coarse && mPolicy != binning::OverflowPolicy::Unbounded ? mDepth : 0u);
    glUseProgram(program);
}

void ClusteredRenderer::occupancy(FrameContext& ctx) {
    gl::DebugGroup g("cluster occupancy");
    const gl::Program& p = ctx.targets.samples() > 1 ? mOccMS : mOccSS;
    if (!p.valid()) {
        // No program: every cluster counts as occupied (correct, just slower).
        const uint32_t all[2] = {0xffffffffu, 0xffffffffu};
        glClearNamedBufferSubData(mOccupancy.id(), GL_RG32UI, 0, GLsizeiptr(mGrid.tiles.tileCount()) * 8, GL_RG_INTEGER,
                                  GL_UNSIGNED_INT, all);
        return;
    }
    glBindTextureUnit(TL_TEX_DEPTH, ctx.targets.hdrDepth());
    bindCompute(p.id(), TL_PASS_COUNT);
    glDispatchCompute(mGrid.tiles.tilesX, mGrid.tiles.tilesY, 1);
    glBindTextureUnit(TL_TEX_DEPTH, 0);
    if (ctx.settings.transparency && ctx.scene.hasTransparent() && mMark.valid()) {
        gl::DebugGroup m("mark transparent surfaces' clusters");
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        glBindFramebuffer(GL_FRAMEBUFFER, ctx.targets.hdrFbo());
        glBindBufferBase(GL_UNIFORM_BUFFER, TL_UBO_FRAME, ctx.frameUbo);
        gl::setUniform(mMark.id(), "uSlices", mGrid.slices);
        mMark.use();
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_FALSE);
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        ctx.scene.draw(DrawClass::Transparent, ctx.eye);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glDepthMask(GL_TRUE);
    }
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
}

void ClusteredRenderer::assignGpu(FrameContext& ctx) {
    gl::DebugGroup g("cluster light assignment (GPU: count, scan, fill)");
    if (!mCull.valid() || !mScan.valid() || !mLightsProg.valid() || !mJoin.valid()) {
        gl::clearBufferWords(mHeaders.id(), size_t(mGrid.clusterCount()) * sizeof(GpuTileHeader));
        return;
    }
    {
        gl::DebugGroup c("light records (rect + slices)");
        bindCompute(mLightsProg.id(), TL_PASS_COUNT);
        glDispatchCompute(divUp(std::max<uint32_t>(ctx.lightCount, 1), 64), 1, 1);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    }
    const uint32_t level = mTwoLevel ? TL_LEVEL_FINE : TL_LEVEL_ONE;
    if (mTwoLevel) buildCoarse();
    {
        gl::DebugGroup c("cull: cluster count");
        bindCompute(mCull.id(), TL_PASS_COUNT, level);
        glDispatchCompute(mGrid.tiles.tilesX, mGrid.tiles.tilesY, 1);
    }
    scan(level);
    if (syncCapacity(false)) scan(level);
    {
        const bool importance = mPolicy == binning::OverflowPolicy::Importance;
        gl::DebugGroup c(importance ? "cull: cluster fill, importance" : "cull: cluster fill");
        bindCompute(mCull.id(), importance ? TL_PASS_IMPORTANCE : TL_PASS_FILL, level);
        glDispatchCompute(mGrid.tiles.tilesX, mGrid.tiles.tilesY, 1);
    }
}

void ClusteredRenderer::scan(uint32_t level) {
    gl::DebugGroup c(level == TL_LEVEL_COARSE ? "prefix sum over coarse tiles" : "prefix sum over clusters");
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    bindCompute(mScan.id(), TL_PASS_COUNT, level);
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

// After a scan, on a configuration's first frame: read its total (one wait on the GPU) and, when
// the lists would not hold it, grow them (within the tile memory budget). True: grown, scan again.
bool ClusteredRenderer::syncCapacity(bool coarse) {
    bool& pending = coarse ? mSyncCoarse : mSyncFine;
    if (!pending) return false;
    pending = false;
    const uint32_t total = gl::readScanTotal(coarse ? mCoarseStats.id() : mStats.id());
    uint32_t& want = coarse ? mWantCoarse : mWantCapacity;
    want = std::max(want, total);
    uint32_t& capacity = coarse ? mCoarseCapacity : mCapacity;
    if (total <= capacity || capacity >= mBudgetEntries) return false;
    gl::DebugGroup g(coarse ? "grow the coarse lists to this frame's total" : "grow the cluster lists to this frame's total");
    const uint64_t entries = std::min<uint64_t>({uint64_t(total) + total / 4, mBudgetEntries, 0xffffffffu / 4});
    gl::Buffer& buf = coarse ? mCoarseIndices : mIndices;
    size_t& bytes = coarse ? mCoarseIndexBytes : mIndexBytes;
    gl::growBuffer(buf, bytes, size_t(entries) * 4, coarse ? "clustered: coarse tile light indices" : "clustered: cluster light indices");
    capacity = uint32_t(std::min<uint64_t>(bytes / 4, mBudgetEntries));
    return true;
}

void ClusteredRenderer::buildCoarse() {
    gl::DebugGroup g("coarse lists (two levels: count, scan, fill)");
    const uint32_t coarse = mCoarseX * mCoarseY;
    gl::clearBufferWords(mCoarseStats.id(), 16);   // the chunks add their visible lights
    {
        gl::DebugGroup c("cull: coarse count");
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        bindCompute(mCull.id(), TL_PASS_COUNT, TL_LEVEL_COARSE);
        glDispatchCompute(coarse, mCoarseChunks, 1);
    }
    scan(TL_LEVEL_COARSE);
    if (syncCapacity(true)) scan(TL_LEVEL_COARSE);
    {
        gl::DebugGroup c("cull: coarse fill");
        bindCompute(mCull.id(), TL_PASS_FILL, TL_LEVEL_COARSE);
        glDispatchCompute(coarse, mCoarseChunks, 1);
    }
    {
        gl::DebugGroup c("coarse tile headers (join the chunks)");
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        bindCompute(mJoin.id(), TL_PASS_COUNT, TL_LEVEL_COARSE);
        glDispatchCompute(divUp(coarse, 64), 1, 1);
    }
    // Coarse tile 0 counted the visible lights; the coarse total goes along for the capacity.
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    glCopyNamedBufferSubData(mCoarseStats.id(), mStats.id(), 0, 0, 4);
    glCopyNamedBufferSubData(mCoarseStats.id(), mStats.id(), 4, 8, 4);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

void ClusteredRenderer::assignCpu(FrameContext& ctx) {
    gl::DebugGroup g("cluster light assignment (CPU)");
    const uint32_t tiles = mGrid.tiles.tileCount(), clusters = mGrid.clusterCount();
    // The CPU needs this frame's occupancy: a synchronous readback (waits for the pre-pass).
    mOccHost.resize(tiles);
    glGetNamedBufferSubData(mOccupancy.id(), 0, GLsizeiptr(tiles) * 8, mOccHost.data());
    auto t0 = Clock::now();
    binning::ClusterOptions o;
    o.bounds = binning::BoundsMethod(mBounds);
    o.overflow = mPolicy;
    o.depth = mDepth;
    binning::binClusters(ctx.lightsWorld, ctx.view, ctx.proj, mGrid, mOccHost, o, mLists, ctx.lightPower);
    ctx.stats.cpuTilingMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    auto u0 = Clock::now();
    // Clamp to the memory budget exactly as the GPU scan does: keep what fits, count the rest.
    mHeaderData.resize(clusters);
    for (uint32_t c = 0; c < clusters; ++c) {
        uint32_t off = mLists.offset[c], n = mLists.count[c];
        uint32_t fits = off >= mBudgetEntries ? 0 : uint32_t(std::min<uint64_t>(n, mBudgetEntries - off));
        mHeaderData[c].data = glm::uvec4(uint32_t(std::min<uint64_t>(off, mBudgetEntries)), fits, mLists.dropped[c] + n - fits, 0);
    }
    size_t entries = std::min<size_t>(mLists.indices.size(), size_t(mBudgetEntries));
    gl::growBuffer(mIndices, mIndexBytes, entries * 4, "clustered: cluster light indices");
    ctx.stats.uploadWaitMs = gl::uploadThrough(mHeaderStaging, mHeaders.id(), mHeaderData.data(), size_t(clusters) * 16) +
                             gl::uploadThrough(mIndexStaging, mIndices.id(), mLists.indices.data(), entries * 4);
    ctx.stats.uploadMs = std::chrono::duration<double, std::milli>(Clock::now() - u0).count() - ctx.stats.uploadWaitMs;
    ctx.stats.uploadBytes = double(clusters * 16 + entries * 4);
    ctx.stats.visibleLights = mLists.visibleLights;
    ctx.stats.maxTileLights = mLists.maxCount();
    ctx.stats.meanTileLights = mLists.meanCount();
    ctx.stats.saturatedTiles = mLists.saturatedClusters();
    ctx.stats.droppedRefs = double(mLists.droppedRefs() + (mLists.totalRefs() - std::min<uint64_t>(mLists.totalRefs(), entries)));
    mListsValid = true;
}

void ClusteredRenderer::summarize() {
    gl::DebugGroup g("per-tile cluster summary");
    if (!mSummaryProg.valid()) return;
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    bindCompute(mSummaryProg.id(), TL_PASS_COUNT);
    glDispatchCompute(divUp(mGrid.tiles.tileCount(), 64), 1, 1);
}

void ClusteredRenderer::queueReadback() {
    const uint32_t tiles = mGrid.tiles.tileCount();
    const GLuint buf = mReadback.begin(16 + size_t(tiles) * 16, {tiles, 0, 0, 0});
    glCopyNamedBufferSubData(mStats.id(), buf, 0, 0, 16);
    glCopyNamedBufferSubData(mSummary.id(), buf, 0, 16, GLsizeiptr(tiles) * 16);
    mReadback.end();
}

void ClusteredRenderer::collectReadback(FrameContext& ctx) {
    mReadback.collect([&](const std::vector<uint32_t>& w, const gl::ReadbackRing::Tags& tag) {
        const uint32_t tiles = tag[0];
        const uint32_t* d = w.data() + 4;   // per tile uvec4(saturated clusters, max count, dropped, occupied)
        uint64_t dropped = 0, occupied = 0, saturated = 0;
        uint32_t maxCount = 0;
        for (uint32_t t = 0; t < tiles; ++t) {
            saturated += d[4 * t];
            maxCount = std::max(maxCount, d[4 * t + 1]);
            dropped += d[4 * t + 2];
            occupied += d[4 * t + 3];
        }
        ctx.stats.visibleLights = double(w[0]);
        ctx.stats.maxTileLights = double(maxCount);
        ctx.stats.meanTileLights = occupied ? double(w[1]) / double(occupied) : 0.0;
        ctx.stats.droppedRefs = double(dropped);
        ctx.stats.saturatedTiles = double(saturated);
        mWantCapacity = std::max(mWantCapacity, w[1]);
        mWantCoarse = std::max(mWantCoarse, w[2]);
    });
}

void ClusteredRenderer::render(FrameContext& ctx) {
    gl::DebugGroup g("clustered");
    mListsValid = false;
    configure(ctx);
    if (!mCpu) collectReadback(ctx);
    beginScenePasses(ctx);
    mPasses.depthPrepass(ctx);
    glBindBufferBase(GL_UNIFORM_BUFFER, TL_UBO_FRAME, ctx.frameUbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_LIGHTS, ctx.lightSsbo);
    ctx.timers.tiling.begin(ctx.frameIndex);
    gl::clearBufferWords(mStats.id(), 16);
    occupancy(ctx);
    if (mCpu) assignCpu(ctx);
    else assignGpu(ctx);
    summarize();
    ctx.timers.tiling.end();
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    ctx.stats.tileMemoryBytes = double(mHeaderBytes + mIndexBytes + mOccBytes + mCountBytes + mSummaryBytes + mSliceBytes + mRecordBytes +
                                       (mTwoLevel ? mCoarseHeaderBytes + mCoarseIndexBytes + mCoarseCountBytes + mCoarseTileBytes : 0));
    // Shading: frame block, lights, the cluster lists and the slice table.
    glBindFramebuffer(GL_FRAMEBUFFER, ctx.targets.hdrFbo());
    glBindBufferBase(GL_UNIFORM_BUFFER, TL_UBO_FRAME, ctx.frameUbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_LIGHTS, ctx.lightSsbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mHeaders.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mIndices.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_CLUSTER_SLICES, mSlices.id());
    gl::setUniform(mShade.id(), "uSlices", mGrid.slices);
    mPasses.shade(ctx, mShade);
    if (!mCpu) queueReadback();
    mRendered = true;
}

const binning::ClusterLists* ClusteredRenderer::clusterLists() const {
    if (!mRendered) return nullptr;
    if (mListsValid) return &mLists;
    const uint32_t tiles = mGrid.tiles.tileCount(), clusters = mGrid.clusterCount();
    std::vector<uint64_t> occ(tiles);
    glm::uvec4 stats(0);
    glGetNamedBufferSubData(mOccupancy.id(), 0, GLsizeiptr(tiles) * 8, occ.data());
    glGetNamedBufferSubData(mStats.id(), 0, 16, &stats);
    binning::ClusterLists& l = mLists;
    l.grid = mGrid;
    l.depth = mDepth;
    l.policy = mPolicy;
    l.occupancy = std::move(occ);
    gl::readListHeaders(mHeaders.id(), mIndices.id(), mIndexBytes, clusters, l.offset, l.count, l.dropped, l.indices);
    l.visibleLights = stats.x;
    mListsValid = true;
    return &mLists;
}

}  // namespace tl
