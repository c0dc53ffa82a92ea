// TiledGpuRenderer: see the header for what the two modes demonstrate. Frame:
//   collect finished stats readbacks -> tile culling (compute: clears, cull, scan/clamp)
//   -> barrier -> depth pre-pass -> tiled shading (tiled_forward.frag, compact lists)
//   -> copy headers into the readback ring + fence.
#include "TiledGpuRenderer.h"

#include <algorithm>
#include <cstdio>

#include "CpuBinner.h"
#include "gpu_shared.h"
#include "../shaders/tiled/tile_cull_shared.h"

namespace tl {

using namespace gpu;

namespace {

// Unbounded lists: first capacity guess (entries) before any readback, and its ceiling.
constexpr uint64_t INITIAL_CAPACITY_CAP = 4u << 20;   // 4 Mi entries = 16 MiB

void setUint(GLuint program, const char* name, uint32_t v) {
    GLint loc = glGetUniformLocation(program, name);
    if (loc >= 0) glProgramUniform1ui(program, loc, v);
}

void clearBuffer(GLuint buffer, size_t bytes) {
    glClearNamedBufferSubData(buffer, GL_R32UI, 0, GLsizeiptr(bytes), GL_RED_INTEGER, GL_UNSIGNED_INT, nullptr);
}

uint32_t divUp(uint32_t a, uint32_t b) { return (a + b - 1) / b; }

// Grows `buf` to hold at least `bytes` (never shrinks); returns its size.
size_t ensureBuffer(gl::Buffer& buf, size_t& have, size_t bytes, const char* name) {
    bytes = std::max<size_t>(bytes, 16);
    if (!buf || have < bytes) {
        buf = gl::makeBuffer(name, bytes, nullptr, 0);
        have = bytes;
    }
    return have;
}

}  // namespace

TiledGpuRenderer::TiledGpuRenderer(Mode mode)
    : mMode(mode),
      mShade("tiled forward (GPU lists)",
             {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "tiled/tiled_forward.frag"}},
             {{"TL_TILE_LAYOUT_TEX3D", "0"}}),
      mCull(mode == Mode::Ordered ? "tile cull (ordered, one workgroup per tile)"
                                  : "tile cull (atomic, one thread per light)",
            {{GL_COMPUTE_SHADER, mode == Mode::Ordered ? "tiled/tile_cull.comp" : "tiled/tile_cull_atomic.comp"}}),
      mScan("tile list prefix sum (unbounded)", {{GL_COMPUTE_SHADER, "tiled/tile_scan.comp"}}),
      mClamp("tile counter clamp (atomic)", {{GL_COMPUTE_SHADER, "tiled/tile_clamp.comp"}}) {
    mShade.build();
    mCull.build();
    mScan.build();
    if (mMode == Mode::Atomic) mClamp.build();
    mStats = gl::makeBuffer(std::string(name()) + ": cull stats (visible, total refs)", 16, nullptr, 0);
}

TiledGpuRenderer::~TiledGpuRenderer() {
    for (Readback& r : mRing)
        if (r.fence) glDeleteSync(r.fence);
}

bool TiledGpuRenderer::reloadShaders(bool force) {
    bool r = mPasses.reload(force);
    if (force) {
        mShade.build();
        mCull.build();
        mScan.build();
        if (mMode == Mode::Atomic) mClamp.build();
        return true;
    }
    r |= mShade.reloadIfChanged();
    r |= mCull.reloadIfChanged();
    r |= mScan.reloadIfChanged();
    if (mMode == Mode::Atomic) r |= mClamp.reloadIfChanged();
    return r;
}

std::string TiledGpuRenderer::shaderErrors() const {
    std::string e = mPasses.errors() + mShade.lastError() + mCull.lastError() + mScan.lastError();
    if (mMode == Mode::Atomic) e += mClamp.lastError();
    return e;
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
    const uint32_t tiles = mGrid.tileCount();
    const std::string n = name();
    ensureBuffer(mHeaders, mHeaderBytes, size_t(tiles) * sizeof(GpuTileHeader), (n + ": tile headers").c_str());
    ensureBuffer(mCounts, mCountBytes, size_t(tiles) * 4, (n + ": tile counters").c_str());
    if (mUnbounded && mMode == Mode::Atomic) ensureBuffer(mCursors, mCursorBytes, size_t(tiles) * 4, (n + ": tile fill cursors").c_str());
    uint64_t entries;
    if (mUnbounded) {
        // No readback inside the frame: start from a guess, grow from the delayed total.
        uint64_t guess = std::min<uint64_t>(uint64_t(tiles) * std::max<uint32_t>(ctx.lightCount, 1), INITIAL_CAPACITY_CAP);
        entries = std::max<uint64_t>({guess, mIndexBytes / 4, uint64_t(mWantCapacity) + mWantCapacity / 4});
        entries = std::min<uint64_t>(entries, 0xffffffffu / 4);
    } else {
        entries = uint64_t(tiles) * mDepth;
    }
    ensureBuffer(mIndices, mIndexBytes, size_t(entries) * 4, (n + ": tile light indices").c_str());
    mCapacity = uint32_t(std::min<uint64_t>(mIndexBytes / 4, 0xffffffffu));
}

void TiledGpuRenderer::bindCullBuffers(GLuint program, uint32_t pass) const {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mHeaders.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mIndices.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_CULL_STATS, mStats.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_COUNTS, mCounts.id());
    if (mCursors) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_CURSORS, mCursors.id());
    setUint(program, "uBounds", mBounds);
    setUint(program, "uDepth", mDepth);
    setUint(program, "uPass", pass);
    setUint(program, "uCapacity", mCapacity);
    glUseProgram(program);
}

void TiledGpuRenderer::scanTiles() {
    gl::DebugGroup g("prefix sum over tiles");
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    bindCullBuffers(mScan.id(), TL_PASS_COUNT);
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

void TiledGpuRenderer::cullOrdered(FrameContext&) {
    const GLuint p = mCull.id();
    if (!mUnbounded) {
        gl::DebugGroup g(mImportance ? "cull: ordered lists, importance" : "cull: ordered lists, drop");
        bindCullBuffers(p, mImportance ? TL_PASS_IMPORTANCE : TL_PASS_DROP);
        glDispatchCompute(mGrid.tilesX, mGrid.tilesY, 1);
        return;
    }
    {
        gl::DebugGroup g("cull: ordered count");
        bindCullBuffers(p, TL_PASS_COUNT);
        glDispatchCompute(mGrid.tilesX, mGrid.tilesY, 1);
    }
    scanTiles();
    {
        gl::DebugGroup g("cull: ordered fill");
        bindCullBuffers(p, TL_PASS_FILL);
        glDispatchCompute(mGrid.tilesX, mGrid.tilesY, 1);
    }
}

void TiledGpuRenderer::cullAtomic(FrameContext& ctx) {
    const GLuint p = mCull.id();
    const uint32_t tiles = mGrid.tileCount();
    const uint32_t groups = divUp(ctx.lightCount, TL_ATOMIC_GROUP_SIZE);
    {
        gl::DebugGroup g("clear tile counters");
        clearBuffer(mCounts.id(), size_t(tiles) * 4);
        if (mUnbounded) clearBuffer(mCursors.id(), size_t(tiles) * 4);
    }
    if (!mUnbounded) {
        {
            gl::DebugGroup g("cull: atomic append, drop");
            bindCullBuffers(p, TL_PASS_DROP);
            glDispatchCompute(groups, 1, 1);
        }
        gl::DebugGroup g("clamp counters into headers");
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        bindCullBuffers(mClamp.id(), TL_PASS_DROP);
        glDispatchCompute(divUp(tiles, TL_CLAMP_GROUP_SIZE), 1, 1);
        return;
    }
    {
        gl::DebugGroup g("cull: atomic count");
        bindCullBuffers(p, TL_PASS_COUNT);
        glDispatchCompute(groups, 1, 1);
    }
    scanTiles();
    {
        gl::DebugGroup g("cull: atomic fill");
        bindCullBuffers(p, TL_PASS_FILL);
        glDispatchCompute(groups, 1, 1);
    }
}

void TiledGpuRenderer::cull(FrameContext& ctx) {
    gl::DebugGroup g("tile culling (compute)");
    glBindBufferBase(GL_UNIFORM_BUFFER, TL_UBO_FRAME, ctx.frameUbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_LIGHTS, ctx.lightSsbo);
    ctx.timers.tiling.begin(ctx.frameIndex);
    clearBuffer(mStats.id(), 16);
    bool ok = mCull.valid() && mScan.valid() && (mMode == Mode::Ordered || mClamp.valid());
    if (ok) {
        if (mMode == Mode::Ordered) cullOrdered(ctx); else cullAtomic(ctx);
    } else {
        // No good program yet: empty lists rather than stale or undefined ones.
        clearBuffer(mHeaders.id(), size_t(mGrid.tileCount()) * sizeof(GpuTileHeader));
    }
    ctx.timers.tiling.end();
    // The fragment pass reads the lists; the readback copy and tileLists() read the buffers.
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    glUseProgram(0);
}

void TiledGpuRenderer::queueReadback() {
    gl::DebugGroup g("copy tile headers for stats readback");
    Readback& r = mRing[mRingNext];
    mRingNext = (mRingNext + 1) % READBACK_RING;
    if (r.fence) { glDeleteSync(r.fence); r.fence = nullptr; }   // never collected: too slow, skip it
    const uint32_t tiles = mGrid.tileCount();
    const size_t bytes = 16 + size_t(tiles) * sizeof(GpuTileHeader);
    if (!r.buffer || r.bytes < bytes) {
        r.buffer = gl::makeBuffer(std::string(name()) + ": stats readback slot", bytes, nullptr, GL_CLIENT_STORAGE_BIT);
        r.bytes = bytes;
    }
    glCopyNamedBufferSubData(mStats.id(), r.buffer.id(), 0, 0, 16);
    glCopyNamedBufferSubData(mHeaders.id(), r.buffer.id(), 0, 16, GLsizeiptr(tiles * sizeof(GpuTileHeader)));
    r.fence = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    const std::string fenceName = std::string(name()) + ": stats readback fence";
    glObjectPtrLabel(r.fence, GLsizei(fenceName.size()), fenceName.c_str());
    r.tiles = tiles;
    r.depth = mDepth;
    r.unbounded = mUnbounded;
}

void TiledGpuRenderer::collectReadback(FrameContext& ctx) {
    // Oldest first; stop at the first copy the GPU has not finished (never wait).
    for (int k = 0; k < READBACK_RING; ++k) {
        Readback& r = mRing[(mRingNext + k) % READBACK_RING];
        if (!r.fence) continue;
        GLenum st = glClientWaitSync(r.fence, GL_SYNC_FLUSH_COMMANDS_BIT, 0);
        if (st != GL_ALREADY_SIGNALED && st != GL_CONDITION_SATISFIED) break;
        glDeleteSync(r.fence);
        r.fence = nullptr;
        std::vector<glm::uvec4> data(1 + r.tiles);
        glGetNamedBufferSubData(r.buffer.id(), 0, GLsizeiptr(data.size() * 16), data.data());
        uint64_t sum = 0, dropped = 0;
        uint32_t maxCount = 0, saturated = 0;
        for (uint32_t t = 0; t < r.tiles; ++t) {
            const glm::uvec4 h = data[1 + t];
            sum += h.y;
            dropped += h.z;
            maxCount = std::max(maxCount, h.y);
            if (!r.unbounded && h.y >= r.depth) ++saturated;
        }
        ctx.stats.visibleLights = double(data[0].x);
        ctx.stats.maxTileLights = double(maxCount);
        ctx.stats.meanTileLights = r.tiles ? double(sum) / r.tiles : 0.0;
        ctx.stats.saturatedTiles = double(saturated);
        ctx.stats.droppedRefs = double(dropped);
        if (r.unbounded) mWantCapacity = std::max(mWantCapacity, data[0].y);
    }
}

void TiledGpuRenderer::render(FrameContext& ctx) {
    gl::DebugGroup g(name());
    mListsValid = false;
    configure(ctx);
    collectReadback(ctx);
    cull(ctx);
    ctx.stats.tileMemoryBytes = double(mHeaderBytes + mIndexBytes);
    beginScenePasses(ctx);
    mPasses.depthPrepass(ctx);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mHeaders.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mIndices.id());
    mPasses.shade(ctx, mShade);
    queueReadback();
    mRendered = true;
}

const binning::TileLists* TiledGpuRenderer::tileLists() const {
    if (!mRendered) return nullptr;
    if (mListsValid) return &mLists;
    // Synchronous: glGetNamedBufferSubData waits for the culling passes to finish.
    const uint32_t tiles = mGrid.tileCount();
    std::vector<glm::uvec4> headers(tiles);
    glm::uvec4 stats(0);
    glGetNamedBufferSubData(mHeaders.id(), 0, GLsizeiptr(tiles * sizeof(GpuTileHeader)), headers.data());
    glGetNamedBufferSubData(mStats.id(), 0, 16, &stats);
    binning::TileLists& l = mLists;
    l.grid = mGrid;
    l.depth = mDepth;
    l.policy = mUnbounded ? binning::OverflowPolicy::Unbounded
               : mImportance ? binning::OverflowPolicy::Importance : binning::OverflowPolicy::Drop;
    l.offset.resize(tiles);
    l.count.resize(tiles);
    l.dropped.resize(tiles);
    size_t used = 0;
    for (uint32_t t = 0; t < tiles; ++t) {
        l.offset[t] = headers[t].x;
        l.count[t] = headers[t].y;
        l.dropped[t] = headers[t].z;
        used = std::max<size_t>(used, size_t(headers[t].x) + headers[t].y);
    }
    used = std::min<size_t>(used, mIndexBytes / 4);
    l.indices.assign(used, 0u);
    if (used) glGetNamedBufferSubData(mIndices.id(), 0, GLsizeiptr(used * 4), l.indices.data());
    l.visibleLights = stats.x;
    mListsValid = true;
    return &mLists;
}

}  // namespace tl
