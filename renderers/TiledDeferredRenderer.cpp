#include "TiledDeferredRenderer.h"

#include <cstdio>

#include "gpu_shared.h"
#include "../shaders/deferred/deferred_shared.h"

namespace tl {

using namespace gpu;

TiledDeferredRenderer::TiledDeferredRenderer()
    : mCullShade("tiled-deferred: cull + shade", {{GL_COMPUTE_SHADER, "deferred/tiled_deferred.comp"}}, {{"TL_GBUFFER_MS", "0"}}),
      mCullShadeMs("tiled-deferred: cull + shade (msaa)", {{GL_COMPUTE_SHADER, "deferred/tiled_deferred.comp"}},
                   {{"TL_GBUFFER_MS", "1"}}),
      mTransparentShade("tiled-deferred: transparent (tiled forward over the candidate lists)",
                        {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "tiled/tiled_forward.frag"}},
                        {{"TL_TILE_LAYOUT_TEX3D", "0"}, {"TL_OVERFLOW_ALL_LIGHTS", "1"}}) {
    glGetIntegerv(GL_MAX_IMAGE_SAMPLES, &mMaxImageSamples);
}

bool TiledDeferredRenderer::reloadShaders(bool force) {
    bool r = mCandidates.reloadShaders(force);
    r |= mGBuffer.reload(force);
    r |= mCullShade.reload(force);
    r |= mCullShadeMs.reload(force);
    r |= mTransparentShade.reload(force);
    return r;
}

std::string TiledDeferredRenderer::shaderErrors() const {
    std::string e = mNotice.empty() ? "" : mNotice + "\n";
    return e + mCandidates.shaderErrors() + mGBuffer.errors() + mCullShade.error() + mCullShadeMs.error() + mTransparentShade.error();
}

void TiledDeferredRenderer::render(FrameContext& ctx) {
    gl::DebugGroup g("tiled-deferred");
    int samples = ctx.targets.samples();
    if (samples > 1 && samples > mMaxImageSamples) {
        mNotice = "tiled-deferred: cannot render MSAA " + std::to_string(samples) +
                  ": the driver stores to multisample images with at most " + std::to_string(mMaxImageSamples) +
                  " samples (GL_MAX_IMAGE_SAMPLES); use msaa 1 or the deferred renderer";
        if (!mNoticePrinted) std::fprintf(stderr, "%s\n", mNotice.c_str());
        mNoticePrinted = true;
        beginScenePasses(ctx);   // leaves the hdr colour cleared
        return;
    }
    mNotice.clear();
    mNoticePrinted = false;
    // Candidate lists: tiled-gpu's culling on this renderer's own 16 px grid, unbounded. With
    // depth_bounds minmax / bitmask they also cull by each tile's depth range in the G-buffer;
    // with transparent surfaces a second set for them, culled by their own depth range per tile
    // (whatever depth_bounds says: it needs the G-buffer's depth for the occlusion test). Either
    // way they run after the geometry pass; else before it, from the light rects alone.
    const bool depthBounded = ctx.settings.depthBounds == "minmax" || ctx.settings.depthBounds == "bitmask";
    const bool afterGeometry = depthBounded || (ctx.settings.transparency && ctx.scene.hasTransparent());
    auto candidates = [&](GLuint depthTexture) {
        Settings s = ctx.settings;
        s.tileSize = int(TL_DEFERRED_TILE);
        s.overflow = "unbounded";
        s.depthBounds = depthBounded ? ctx.settings.depthBounds : "off";
        s.bounds = "sphere";   // conservative: the naive corner method would lose lights at the near plane
        FrameContext c{s, ctx.scene, ctx.targets, ctx.view, ctx.proj, ctx.eye, ctx.frameUbo, ctx.lightSsbo,
                       ctx.lightCount, ctx.lightsWorld, ctx.frameIndex, ctx.stats, ctx.timers, ctx.lightPower};
        mCandidates.setTransparentRangeAlways(true);
        mCandidates.cullOnly(c, depthTexture);
        // A capacity overflow only makes those tiles test all lights: the image loses nothing.
        ctx.stats.droppedRefs = 0;
        ctx.stats.saturatedTiles = 0;
    };
    if (!afterGeometry) candidates(0);
    mGBuffer.ensure(ctx.targets);
    beginScenePasses(ctx);
    mGBuffer.geometryPass(ctx);
    if (afterGeometry) candidates(mGBuffer.depthTexture());
    ctx.timers.shading.begin(ctx.frameIndex);
    {
        gl::DebugGroup c("tiled cull + shade (compute)");
        const gl::Program& p = samples > 1 ? mCullShadeMs.get() : mCullShade.get();
        if (p.valid()) {
            glm::mat4 inv = inverseViewProj(ctx);
            p.use();
            glProgramUniformMatrix4fv(p.id(), TL_LOC_INV_VIEW_PROJ, 1, GL_FALSE, &inv[0][0]);
            mGBuffer.bindTextures();
            glBindBufferBase(GL_UNIFORM_BUFFER, TL_UBO_FRAME, ctx.frameUbo);
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_LIGHTS, ctx.lightSsbo);
            // The opaque candidates (the transparent set, when there is one, is culled by the
            // transparent fragments' depths: not valid for opaque pixels).
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mCandidates.tileHeaderBuffer());
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mCandidates.tileIndexBuffer());
            glBindImageTexture(TL_IMG_HDR, mGBuffer.hdrColor(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
            GLuint gx = (GLuint(ctx.targets.width()) + TL_DEFERRED_TILE - 1) / TL_DEFERRED_TILE;
            GLuint gy = (GLuint(ctx.targets.height()) + TL_DEFERRED_TILE - 1) / TL_DEFERRED_TILE;
            glDispatchCompute(gx, gy, 1);
            glMemoryBarrier(GL_FRAMEBUFFER_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
            glBindImageTexture(TL_IMG_HDR, 0, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
        }
    }
    if (ctx.settings.transparency && ctx.scene.hasTransparent()) {
        // Transparent surfaces: tiled forward over the candidates (their light rects and, with
        // the transparent set, the transparent fragments' depth range), not over every light:
        // 1M lights stay affordable.
        glBindBufferBase(GL_UNIFORM_BUFFER, TL_UBO_FRAME, ctx.frameUbo);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_LIGHTS, ctx.lightSsbo);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_HEADERS, mCandidates.transparentHeaderBuffer());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_INDICES, mCandidates.transparentIndexBuffer());
        mGBuffer.transparentPass(ctx, &mTransparentShade.get());
    }
    restoreDefaultState();
    ctx.timers.shading.end();
}

}  // namespace tl
