#include "TiledCpuRenderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cfloat>
#include <cstring>

#include "gpu_shared.h"
#include "../shaders/tiled/tile_cull_shared.h"

namespace tl {

using namespace gpu;
using Clock = std::chrono::steady_clock;

static double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

TiledCpuRenderer::TiledCpuRenderer()
    : mShadeCompact("tiled forward (compact lists)",
                    {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "tiled/tiled_forward.frag"}},
                    {{"TL_TILE_LAYOUT_TEX3D", "0"}}),
      mShadeTex3d("tiled forward (texture3d lists)",
                  {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "tiled/tiled_forward.frag"}},
                  {{"TL_TILE_LAYOUT_TEX3D", "1"}}),
      mRefine("depth bounds for the CPU lists (refine)", {{GL_COMPUTE_SHADER, "tiled/tile_refine.comp"}}) {
    mShadeCompact.build();
    mShadeTex3d.build();
    mRefine.build();
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &mMax3d);
}

bool TiledCpuRenderer::reloadShaders(bool force) {
    bool r = mPasses.reload(force);
    r |= mTileDepth.reload(force);
    if (force) { mShadeCompact.build(); mShadeTex3d.build(); mRefine.build(); return true; }
    r |= mShadeCompact.reloadIfChanged();
    r |= mShadeTex3d.reloadIfChanged();
    r |= mRefine.reloadIfChanged();
    return r;
}

std::string TiledCpuRenderer::shaderErrors() const {
    return mPasses.errors() + mShadeCompact.lastError() + mShadeTex3d.lastError() + mTileDepth.errors() + mRefine.lastError();
}

void TiledCpuRenderer::binLights(FrameContext& ctx) {
    const Settings& s = ctx.settings;
    binning::BinningOptions o;
    o.bounds = binning::parseBoundsMethod(s.bounds).value_or(binning::BoundsMethod::Sphere);
    o.overflow = binning::parseOverflowPolicy(s.overflow).value_or(binning::OverflowPolicy::Drop);
    o.variant = binning::parseCpuTilerVariant(s.cpuTiler).value_or(binning::CpuTilerVariant::Fast);
    o.tileDepth = uint32_t(s.tileDepth);
    // texture3d: the depth axis is bounded by the GL limit (layer 0 holds the count).
    if (s.cpuLayout == "texture3d" && o.tileDepth + 1 > uint32_t(mMax3d)) o.tileDepth = uint32_t(mMax3d - 1);
    o.threads = s.cpuThreads;
    o.refineRows = s.rowSpans;
    mBinner.setOptions(o);
    binning::TileGrid grid = binning::TileGrid::make(uint32_t(ctx.targets.width()), uint32_t(ctx.targets.height()), uint32_t(s.tileSize));
    // Importance: the tiles' depth ranges of the newest frame the GPU has finished (1-3 frames
    // late, never waited for), so full tiles keep the lights that reach their surfaces.
    // (its CPU work -- the readback, the transparent boxes -- is part of cpu_tiling_ms)
    auto t0 = Clock::now();
    std::span<const glm::vec2> depth;
    if (o.overflow == binning::OverflowPolicy::Importance) depth = lastTileDepth(ctx, grid);
    else mDepthReadback.collect([](const std::vector<uint32_t>&, const gl::ReadbackRing::Tags&) {});
    mBinner.bin(ctx.lightsWorld, ctx.view, ctx.proj, grid, mLists, depth, ctx.lightPower);
    ctx.stats.cpuTilingMs = msSince(t0);
    ctx.stats.cpuTilingThreads = mBinner.lastThreads();
    ctx.stats.visibleLights = mLists.visibleLights;
    ctx.stats.maxTileLights = mLists.maxCount();
    ctx.stats.meanTileLights = mLists.meanCount();
    ctx.stats.saturatedTiles = mLists.saturatedTiles();
    ctx.stats.droppedRefs = double(mLists.droppedRefs());
}

void TiledCpuRenderer::uploadCompact(FrameContext& ctx) {
    auto t0 = Clock::now();
    // Pack straight into the staging memory: fixed-depth lists (drop / importance) may have holes
    // past each tile's count (the thesis tiler's fixed stride); the GPU gets only the refs,
    // prefix-summed. Lists that are packed already (the fast tiler's, unbounded ones) go in one copy.
    const size_t tiles = mLists.count.size();
    auto* hdr = static_cast<GpuTileHeader*>(mHeaders.map(tiles * sizeof(GpuTileHeader)));
    uint32_t refs = 0;
    bool packed = true;
    for (size_t t = 0; t < tiles; ++t) {
        hdr[t].data = glm::uvec4(refs, mLists.count[t], mLists.dropped[t], 0);
        packed &= mLists.offset[t] == refs;
        refs += mLists.count[t];
    }
    // (the staging memory is write-only: the offsets are recounted, never read back from it)
    auto* dst = static_cast<uint32_t*>(mIndices.map(std::max<size_t>(refs, 1) * 4));
    if (refs == 0) dst[0] = 0;
    else if (packed) std::memcpy(dst, mLists.indices.data(), size_t(refs) * 4);
    else
        for (size_t t = 0, o = 0; t < tiles; o += mLists.count[t++])
            std::memcpy(dst + o, mLists.indices.data() + mLists.offset[t], size_t(mLists.count[t]) * 4);
    mPackedRefs = refs;
    size_t bytes = mHeaders.commit(tiles * sizeof(GpuTileHeader));
    bytes += mIndices.commit(std::max<size_t>(refs, 1) * 4);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mHeaders.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mIndices.id());
    ctx.stats.uploadWaitMs = mHeaders.waitMs() + mIndices.waitMs();
    ctx.stats.uploadMs = msSince(t0) - ctx.stats.uploadWaitMs;
    ctx.stats.uploadBytes = double(bytes);
    ctx.stats.tileMemoryBytes = double(mHeaders.capacity() + mIndices.capacity());
}

size_t TiledCpuRenderer::uploadHeadersOnly(double& waitMs) {
    size_t tiles = mLists.count.size();
    auto* hdr = static_cast<GpuTileHeader*>(mHeaders.map(tiles * sizeof(GpuTileHeader)));
    for (size_t t = 0; t < tiles; ++t) hdr[t].data = glm::uvec4(mLists.offset[t], mLists.count[t], mLists.dropped[t], 0);
    waitMs = mHeaders.waitMs();
    return mHeaders.commit(tiles * sizeof(GpuTileHeader));
}

void TiledCpuRenderer::uploadTexture3d(FrameContext& ctx, bool headersToo) {
    auto t0 = Clock::now();
    int tx = mLists.grid.tilesX, ty = mLists.grid.tilesY;
    int depth = int(mLists.policy == binning::OverflowPolicy::Unbounded ? std::max<uint32_t>(1, mLists.maxCount()) : mLists.depth);
    depth = std::min(depth, int(mMax3d) - 1);
    bool use16 = ctx.lightCount < 65536;
    if (!mTex3d || tx != mTexW || ty != mTexH || depth + 1 != mTexD || use16 != mTex16) {
        mTex3d = gl::makeTexture(GL_TEXTURE_3D, "tile lists 3D texture (thesis layout)");
        glTextureStorage3D(mTex3d.id(), 1, use16 ? GL_R16UI : GL_R32UI, tx, ty, depth + 1);
        // Integer textures must not use a mipmapped/linear filter or they are incomplete.
        glTextureParameteri(mTex3d.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(mTex3d.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        mTexW = tx; mTexH = ty; mTexD = depth + 1; mTex16 = use16;
    }
    const size_t layer = size_t(tx) * ty;
    // Only layers 0 .. (the longest list this frame) are built and uploaded: the shader reads a
    // tile's layers 1..count, so the slots past a tile's count -- and the layers above the
    // longest list, left from earlier frames -- are never read and need neither zeroing nor
    // uploading (at 1024 Sponza lights, depth 512: ~1/4 of the volume).
    const int layers = int(std::min<uint32_t>(mLists.maxCount(), uint32_t(depth))) + 1;
    const size_t n = layer * size_t(layers);
    // Built layer-major in client memory (scattered writes), then one sequential copy into the
    // staging slot the texture upload reads as a pixel-unpack buffer.
    auto fill = [&](auto& data) {
        if (data.size() < n) data.resize(n);
        for (size_t t = 0; t < layer; ++t) {
            uint32_t c = std::min<uint32_t>(mLists.count[t], uint32_t(depth));
            data[t] = decltype(data[0] + 0)(c);
            const uint32_t* src = mLists.indices.data() + mLists.offset[t];
            for (uint32_t i = 0; i < c; ++i) data[(size_t(i) + 1) * layer + t] = decltype(data[0] + 0)(src[i]);
        }
    };
    const void* data;
    size_t bytes;
    if (use16) { fill(mTex16Data); data = mTex16Data.data(); bytes = n * 2; }
    else { fill(mTex32Data); data = mTex32Data.data(); bytes = n * 4; }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const GLenum type = use16 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT;
    if (void* p = mTexStaging.begin(bytes)) {
        std::memcpy(p, data, bytes);
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, mTexStaging.buffer());
        glTextureSubImage3D(mTex3d.id(), 0, 0, 0, 0, tx, ty, layers, GL_RED_INTEGER, type, nullptr);
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
        mTexStaging.end();
    } else {
        glTextureSubImage3D(mTex3d.id(), 0, 0, 0, 0, tx, ty, layers, GL_RED_INTEGER, type, data);
    }
    glBindTextureUnit(TL_TEX_TILE3D, mTex3d.id());
    double headerWait = 0;
    const size_t headerBytes = headersToo ? uploadHeadersOnly(headerWait) : 0;
    ctx.stats.uploadWaitMs = mTexStaging.waitMs() + headerWait;
    ctx.stats.uploadMs = msSince(t0) - ctx.stats.uploadWaitMs;
    ctx.stats.uploadBytes = double(bytes + headerBytes);
    ctx.stats.tileMemoryBytes = double(layer * size_t(mTexD) * (use16 ? 2 : 4));   // (the whole texture)
}

std::span<const glm::vec2> TiledCpuRenderer::lastTileDepth(const FrameContext& ctx, const binning::TileGrid& grid) {
    const gl::ReadbackRing::Tags want{grid.tilesX, grid.tilesY, grid.tileSize, grid.width};
    mDepthReadback.collect([&](const std::vector<uint32_t>& words, const gl::ReadbackRing::Tags& tags) {
        if (tags != want || words.size() < size_t(grid.tileCount()) * 4) return;
        mOpaqueDepth.resize(grid.tileCount());
        for (size_t t = 0; t < mOpaqueDepth.size(); ++t) {
            std::memcpy(&mOpaqueDepth[t].x, &words[t * 4], 4);
            std::memcpy(&mOpaqueDepth[t].y, &words[t * 4 + 1], 4);
        }
        mOpaqueDepthTags = tags;
    });
    // None: another grid, another scene, or no readback issued in the last 4 frames (importance
    // was off, or only the tiler comparison's shadow binning ran): stale ranges would misrank.
    if (mOpaqueDepthTags != want || mOpaqueDepth.size() != grid.tileCount() || mDepthScene != &ctx.scene ||
        ctx.frameIndex > mDepthIssuedFrame + 4)
        return {};
    mBinDepth = mOpaqueDepth;
    if (!ctx.settings.transparency || !ctx.scene.hasTransparent()) return mBinDepth;
    widenForTransparent(mBinDepth, ctx.scene.transparentBoxes(), ctx.view, ctx.proj, grid);
    return mBinDepth;
}

// The CPU lists light the transparent surfaces too, which may lie in front of the opaque ones or
// over the background: where a transparent piece's box may show (its screen rect in this view, a
// tile wider), a tile's range becomes the hull of its own and the box's view-distance range.
void TiledCpuRenderer::widenForTransparent(std::span<glm::vec2> ranges, std::span<const Aabb> boxes, const glm::mat4& view,
                                           const glm::mat4& proj, const binning::TileGrid& grid) {
    if (ranges.size() != grid.tileCount()) return;
    const float S = float(grid.tileSize), nearD = proj[3][2] / (proj[2][2] - 1.0f);   // (GL perspective)
    for (const Aabb& tb : boxes) {
        // The piece's box in view space (the 8 corners' bounds), cut to the part at or beyond the
        // near plane, projected: a conservative screen rect and view-distance range.
        glm::vec3 lo(FLT_MAX), hi(-FLT_MAX);
        for (int c = 0; c < 8; ++c) {
            const glm::vec3 p((c & 1) ? tb.max.x : tb.min.x, (c & 2) ? tb.max.y : tb.min.y, (c & 4) ? tb.max.z : tb.min.z);
            const glm::vec3 v(view * glm::vec4(p, 1.0f));
            lo = glm::min(lo, v), hi = glm::max(hi, v);
        }
        const float dLo = std::max(-hi.z, nearD), dHi = -lo.z;
        if (dHi < nearD) continue;   // wholly in front of the near plane (behind the eye)
        hi.z = std::min(hi.z, -nearD);
        float x0 = FLT_MAX, y0 = FLT_MAX, x1 = -FLT_MAX, y1 = -FLT_MAX;
        for (int c = 0; c < 8; ++c) {
            const glm::vec4 q = proj * glm::vec4((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z, 1.0f);
            x0 = std::min(x0, q.x / q.w), x1 = std::max(x1, q.x / q.w), y0 = std::min(y0, q.y / q.w), y1 = std::max(y1, q.y / q.w);
        }
        // NDC -> window pixels (y up, as the tile rows) -> tiles, widened by a tile; off screen: empty
        auto tileOf = [&](float ndc, uint32_t px) { return int(std::floor(std::clamp((ndc * 0.5f + 0.5f) * float(px) / S, -2.0f, 65536.0f))); };
        const int tx0 = std::max(0, tileOf(x0, grid.width) - 1), tx1 = std::min(int(grid.tilesX) - 1, tileOf(x1, grid.width) + 1);
        const int ty0 = std::max(0, tileOf(y0, grid.height) - 1), ty1 = std::min(int(grid.tilesY) - 1, tileOf(y1, grid.height) + 1);
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) {
                glm::vec2& z = ranges[grid.index(uint32_t(tx), uint32_t(ty))];
                z = glm::vec2(std::min(z.x, dLo), std::max(z.y, dHi));   // (an empty range: the box's)
            }
    }
}

// Importance (drop / unbounded do not use it): this frame's tile depth ranges (the refinement's
// when depth bounds are on, else a min/max pass of their own) into the readback ring, for the
// binning of a later frame.
void TiledCpuRenderer::readBackTileDepth(FrameContext& ctx, bool refined) {
    const binning::TileGrid& grid = mLists.grid;
    if (!refined) {
        gl::DebugGroup g("tile depth ranges for the importance of later frames");
        if (mTimeRefinement) ctx.timers.tiling.begin(ctx.frameIndex);
        mTileDepth.run(ctx, grid, TL_DEPTHB_MINMAX);
        if (mTimeRefinement) ctx.timers.tiling.end();
        ctx.stats.tileMemoryBytes += double(mTileDepth.bytes());
    }
    const size_t bytes = size_t(grid.tileCount()) * 16;
    GLuint slot = mDepthReadback.begin(bytes, {grid.tilesX, grid.tilesY, grid.tileSize, grid.width});
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);   // (the copy reads what the compute pass wrote)
    glCopyNamedBufferSubData(mTileDepth.buffer(), slot, 0, 0, GLsizeiptr(bytes));
    mDepthReadback.end();
    mDepthIssuedFrame = ctx.frameIndex;
    mDepthScene = &ctx.scene;
}

GLuint TiledCpuRenderer::tileHeaderBuffer() const {
    // The texture3d layout uploads no headers; the compact headers are kept current for
    // overlays either way (cheap: 16 bytes a tile). With depth bounds: the refined lists.
    return mLastRefined ? mRefinedHeaders.id() : mHeaders.id();
}

GLuint TiledCpuRenderer::tileIndexBuffer() const {
    if (mLastRefined) return mRefinedIndices.id();
    return mLastTex3d ? 0 : mIndices.id();
}

const binning::TileLists* TiledCpuRenderer::tileLists() const {
    if (!mLastRefined) return &mLists;
    if (!mRefinedListsValid) {
        binning::TileLists& l = mRefinedLists;
        l.grid = mLists.grid;
        l.depth = mLists.depth;
        l.policy = mLists.policy;
        l.visibleLights = mLists.visibleLights;
        gl::readListHeaders(mRefinedHeaders.id(), mRefinedIndices.id(), mRefinedIndexBytes, mLists.grid.tileCount(), l.offset,
                            l.count, l.dropped, l.indices);
        mRefinedListsValid = true;
    }
    return &mRefinedLists;
}

std::vector<glm::vec2> TiledCpuRenderer::tileDepthBounds() const {
    return mLastRefined ? mTileDepth.read(mLists.grid.tileCount()) : std::vector<glm::vec2>{};
}

// After the depth pre-pass: the tiles' depth bounds, then each uploaded list (mHeaders /
// mIndices) shortened to the lights passing them into mRefinedHeaders / mRefinedIndices, which
// stay bound at the tile-list slots for the opaque shading.
void TiledCpuRenderer::refine(FrameContext& ctx, uint32_t depthMode) {
    gl::DebugGroup g("depth bounds for the CPU lists (tile depth, then refine)");
    if (mTimeRefinement) ctx.timers.tiling.begin(ctx.frameIndex);
    const binning::TileGrid& grid = mLists.grid;
    mTileDepth.run(ctx, grid, depthMode);
    const size_t tiles = grid.tileCount();
    gl::growBuffer(mRefinedHeaders, mRefinedHeaderBytes, tiles * sizeof(GpuTileHeader), "tiled-cpu: refined tile headers (depth bounds)");
    gl::growBuffer(mRefinedIndices, mRefinedIndexBytes, std::max<size_t>(mPackedRefs, 4) * 4,
                   "tiled-cpu: refined tile light indices (depth bounds)");
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_COARSE_HEADERS, mHeaders.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_COARSE_INDICES, mIndices.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mRefinedHeaders.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mRefinedIndices.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_DEPTH, mTileDepth.buffer());
    gl::setUniform(mRefine.id(), "uDepthMode", depthMode);
    mRefine.use();
    glDispatchCompute(grid.tilesX, grid.tilesY, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    if (mTimeRefinement) ctx.timers.tiling.end();
    ctx.stats.tileMemoryBytes += double(mTileDepth.bytes() + mRefinedHeaderBytes + mRefinedIndexBytes);
}

void TiledCpuRenderer::render(FrameContext& ctx) {
    gl::DebugGroup g("tiled-cpu");
    mRefinedListsValid = false;
    binLights(ctx);
    const uint32_t depthMode = TileDepthBounds::parseMode(ctx.settings.depthBounds);
    // (without a good refine program: the CPU lists unrefined, still correct)
    const bool refined = depthMode != TL_DEPTHB_OFF && mRefine.valid();
    const bool tex3d = ctx.settings.cpuLayout == "texture3d" && !refined;
    mLastTex3d = tex3d;
    mLastRefined = refined;
    {
        gl::DebugGroup u("upload tile lists");
        if (tex3d) {
            uploadTexture3d(ctx, ctx.settings.overlay != "none");
        } else {
            uploadCompact(ctx);
        }
    }
    beginScenePasses(ctx);
    mPasses.depthPrepass(ctx);
    std::function<void()> transparent;
    if (refined) refine(ctx, depthMode);
    if (mLists.policy == binning::OverflowPolicy::Importance) readBackTileDepth(ctx, refined);
    if (refined) {
        // The refined lists hold the lights near the opaque depth: the transparent draws read
        // the CPU lists, valid for any surface.
        transparent = [this] {
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mHeaders.id());
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mIndices.id());
        };
    }
    mPasses.shade(ctx, tex3d ? mShadeTex3d : mShadeCompact, transparent);
}

}  // namespace tl
