#include "TiledCpuRenderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "gpu_shared.h"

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
                  {{"TL_TILE_LAYOUT_TEX3D", "1"}}) {
    mShadeCompact.build();
    mShadeTex3d.build();
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &mMax3d);
}

bool TiledCpuRenderer::reloadShaders(bool force) {
    bool r = mPasses.reload(force);
    if (force) { mShadeCompact.build(); mShadeTex3d.build(); return true; }
    r |= mShadeCompact.reloadIfChanged();
    r |= mShadeTex3d.reloadIfChanged();
    return r;
}

std::string TiledCpuRenderer::shaderErrors() const {
    return mPasses.errors() + mShadeCompact.lastError() + mShadeTex3d.lastError();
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
    mBinner.setOptions(o);
    binning::TileGrid grid = binning::TileGrid::make(uint32_t(ctx.targets.width()), uint32_t(ctx.targets.height()), uint32_t(s.tileSize));
    auto t0 = Clock::now();
    mBinner.bin(ctx.lightsWorld, ctx.view, ctx.proj, grid, mLists);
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
    // Pack: fixed-depth lists (drop/importance) have holes past each tile's count; the GPU
    // gets only the refs, prefix-summed (unbounded lists are packed already).
    size_t tiles = mLists.count.size();
    mHeaderData.resize(tiles);
    mPacked.clear();
    mPacked.reserve(size_t(mLists.totalRefs()));
    for (size_t t = 0; t < tiles; ++t) {
        mHeaderData[t].data = glm::uvec4(uint32_t(mPacked.size()), mLists.count[t], mLists.dropped[t], 0);
        const uint32_t* src = mLists.indices.data() + mLists.offset[t];
        mPacked.insert(mPacked.end(), src, src + mLists.count[t]);
    }
    if (mPacked.empty()) mPacked.push_back(0);
    size_t bytes = mHeaders.upload(mHeaderData.data(), tiles * sizeof(GpuTileHeader));
    bytes += mIndices.upload(mPacked.data(), mPacked.size() * 4);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mHeaders.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mIndices.id());
    ctx.stats.uploadMs = msSince(t0);
    ctx.stats.uploadBytes = double(bytes);
    ctx.stats.tileMemoryBytes = double(mHeaders.capacity() + mIndices.capacity());
}

void TiledCpuRenderer::uploadHeadersOnly() {
    size_t tiles = mLists.count.size();
    mHeaderData.resize(tiles);
    for (size_t t = 0; t < tiles; ++t) mHeaderData[t].data = glm::uvec4(mLists.offset[t], mLists.count[t], mLists.dropped[t], 0);
    mHeaders.upload(mHeaderData.data(), tiles * sizeof(gpu::GpuTileHeader));
}

void TiledCpuRenderer::uploadTexture3d(FrameContext& ctx) {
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
    size_t layer = size_t(tx) * ty;
    size_t n = layer * size_t(mTexD);
    auto fill = [&](auto& data) {
        data.assign(n, 0);
        for (size_t t = 0; t < layer; ++t) {
            uint32_t c = std::min<uint32_t>(mLists.count[t], uint32_t(depth));
            data[t] = decltype(data[0] + 0)(c);
            const uint32_t* src = mLists.indices.data() + mLists.offset[t];
            for (uint32_t i = 0; i < c; ++i) data[(size_t(i) + 1) * layer + t] = decltype(data[0] + 0)(src[i]);
        }
    };
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    size_t bytes;
    if (use16) {
        fill(mTex16Data);
        glTextureSubImage3D(mTex3d.id(), 0, 0, 0, 0, tx, ty, mTexD, GL_RED_INTEGER, GL_UNSIGNED_SHORT, mTex16Data.data());
        bytes = n * 2;
    } else {
        fill(mTex32Data);
        glTextureSubImage3D(mTex3d.id(), 0, 0, 0, 0, tx, ty, mTexD, GL_RED_INTEGER, GL_UNSIGNED_INT, mTex32Data.data());
        bytes = n * 4;
    }
    glBindTextureUnit(TL_TEX_TILE3D, mTex3d.id());
    ctx.stats.uploadMs = msSince(t0);
    ctx.stats.uploadBytes = double(bytes);
    ctx.stats.tileMemoryBytes = double(bytes);
}

GLuint TiledCpuRenderer::tileHeaderBuffer() const {
    // The texture3d layout uploads no headers; the compact headers are kept current for
    // overlays either way (cheap: 16 bytes a tile).
    return mHeaders.id();
}

void TiledCpuRenderer::render(FrameContext& ctx) {
    gl::DebugGroup g("tiled-cpu");
    binLights(ctx);
    bool tex3d = ctx.settings.cpuLayout == "texture3d";
    mLastTex3d = tex3d;
    {
        gl::DebugGroup u("upload tile lists");
        if (tex3d) {
            uploadTexture3d(ctx);
            if (ctx.settings.overlay != "none") uploadHeadersOnly();
        } else {
            uploadCompact(ctx);
        }
    }
    beginScenePasses(ctx);
    mPasses.depthPrepass(ctx);
    mPasses.shade(ctx, tex3d ? mShadeTex3d : mShadeCompact);
}

}  // namespace tl
