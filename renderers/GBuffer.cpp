#include "GBuffer.h"

#include <stdexcept>
#include <string>

#include "gpu_shared.h"
#include "../shaders/deferred/deferred_shared.h"

namespace tl {

using namespace gpu;

GBuffer::GBuffer()
    : mGeometry("deferred: g-buffer", {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "deferred/gbuffer.frag"}}),
      mCentreDepth("deferred: msaa centre depth",
                   {{GL_VERTEX_SHADER, "deferred/fullscreen.vert"}, {GL_FRAGMENT_SHADER, "deferred/centre_depth.frag"}}),
      mEdge("deferred: msaa edge mask", {{GL_VERTEX_SHADER, "deferred/fullscreen.vert"}, {GL_FRAGMENT_SHADER, "deferred/edge_mask.frag"}},
            {{"TL_GBUFFER_MS", "1"}}),
      mForward("deferred: transparent (forward shading)",
               {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "forward/forward.frag"}}) {
    mEmptyVao = gl::makeVertexArray("deferred fullscreen VAO");
}

bool GBuffer::reload(bool force) {
    bool r = mGeometry.reload(force);
    r |= mCentreDepth.reload(force);
    r |= mEdge.reload(force);
    r |= mForward.reload(force);
    return r;
}

std::string GBuffer::errors() const { return mGeometry.error() + mCentreDepth.error() + mEdge.error() + mForward.error(); }

GLuint hdrColorTexture(const RenderTargets& targets) {
    GLint id = 0;
    glGetNamedFramebufferAttachmentParameteriv(targets.hdrFbo(), GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME, &id);
    return GLuint(id);
}

glm::mat4 inverseViewProj(const FrameContext& ctx) {
    return glm::mat4(glm::inverse(glm::dmat4(ctx.proj) * glm::dmat4(ctx.view)));
}

void restoreDefaultState() {
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
    glStencilMask(0xff);
    glDisable(GL_DEPTH_CLAMP);
    glCullFace(GL_BACK);
    glEnable(GL_CULL_FACE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

void GBuffer::ensure(const RenderTargets& t) {
    int w = t.width(), h = t.height(), samples = t.samples();
    if (w != mWidth || h != mHeight || samples != mSamples) {
        mWidth = w; mHeight = h; mSamples = samples;
        bool ms = samples > 1;
        GLenum target = ms ? GL_TEXTURE_2D_MULTISAMPLE : GL_TEXTURE_2D;
        auto make = [&](gl::Texture& tex, GLenum format, const char* name) {
            tex = gl::makeTexture(target, name);
            if (ms) {
                glTextureStorage2DMultisample(tex.id(), samples, format, w, h, GL_TRUE);
            } else {
                glTextureStorage2D(tex.id(), 1, format, w, h);
                glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
                glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
            }
        };
        make(mAlbedoSpec, GL_RGBA16F, "g-buffer albedo + specular");
        make(mNormal, GL_RG16, "g-buffer normal (octahedral)");
        make(mDepthShininess, GL_RG32F, "g-buffer centre depth + shininess");
        make(mDepthStencil, GL_DEPTH32F_STENCIL8, "g-buffer depth + edge stencil");
        mGFbo = gl::makeFramebuffer("g-buffer FBO");
        glNamedFramebufferTexture(mGFbo.id(), GL_COLOR_ATTACHMENT0, mAlbedoSpec.id(), 0);
        glNamedFramebufferTexture(mGFbo.id(), GL_COLOR_ATTACHMENT1, mNormal.id(), 0);
        glNamedFramebufferTexture(mGFbo.id(), GL_COLOR_ATTACHMENT2, mDepthShininess.id(), 0);
        glNamedFramebufferTexture(mGFbo.id(), GL_DEPTH_STENCIL_ATTACHMENT, mDepthStencil.id(), 0);
        const GLenum bufs[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
        glNamedFramebufferDrawBuffers(mGFbo.id(), 3, bufs);
        mTransparentFbo = gl::makeFramebuffer("deferred transparent FBO (hdr colour + g-buffer depth)");
        glNamedFramebufferTexture(mTransparentFbo.id(), GL_DEPTH_STENCIL_ATTACHMENT, mDepthStencil.id(), 0);
        mLightDepth = gl::Texture();
        if (ms) make(mLightDepth, GL_DEPTH32F_STENCIL8, "deferred lighting depth (centre depths) + edge stencil");
        mLightFbo = gl::makeFramebuffer("deferred lighting FBO (hdr colour + lighting depth)");
        glNamedFramebufferTexture(mLightFbo.id(), GL_DEPTH_STENCIL_ATTACHMENT, ms ? mLightDepth.id() : mDepthStencil.id(), 0);
        mHdrColor = 0;
    }
    GLuint hdr = hdrColorTexture(t);
    glNamedFramebufferTexture(mLightFbo.id(), GL_COLOR_ATTACHMENT0, hdr, 0);
    glNamedFramebufferTexture(mTransparentFbo.id(), GL_COLOR_ATTACHMENT0, hdr, 0);
    if (hdr != mHdrColor) {
        mHdrColor = hdr;
        for (GLuint fbo : {mGFbo.id(), mLightFbo.id(), mTransparentFbo.id()})
            if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
                throw std::runtime_error("incomplete g-buffer framebuffer (" + std::to_string(w) + "x" + std::to_string(h) + ", " +
                                         std::to_string(samples) + " samples)");
    }
}

void GBuffer::bindTextures() const {
    GLuint tex[3] = {mAlbedoSpec.id(), mNormal.id(), mDepthShininess.id()};
    glBindTextures(TL_TEX_GBUFFER_ALBEDO_SPEC, 3, tex);
}

void GBuffer::geometryPass(FrameContext& ctx) {
    gl::DebugGroup g("g-buffer (opaque + alpha-masked)");
    ctx.timers.depth.begin(ctx.frameIndex);
    glBindFramebuffer(GL_FRAMEBUFFER, mGFbo.id());
    const float zero[4] = {0, 0, 0, 0};
    const float farDepth[4] = {1, 0, 0, 0};
    glClearNamedFramebufferfv(mGFbo.id(), GL_COLOR, 0, zero);
    glClearNamedFramebufferfv(mGFbo.id(), GL_COLOR, 1, zero);
    glClearNamedFramebufferfv(mGFbo.id(), GL_COLOR, 2, farDepth);
    glClearNamedFramebufferfi(mGFbo.id(), GL_DEPTH_STENCIL, 0, 1.0f, 0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
    const gl::Program& p = mGeometry.get();
    if (p.valid()) {
        p.use();
        ctx.scene.draw(DrawClass::Opaque, ctx.eye);
    }
    ctx.timers.depth.end();
}

void GBuffer::msaaPrepass(FrameContext&) {
    glBindFramebuffer(GL_FRAMEBUFFER, mLightFbo.id());
    bindTextures();
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glBindVertexArray(mEmptyVao.id());
    glClearNamedFramebufferfi(mLightFbo.id(), GL_DEPTH_STENCIL, 0, 1.0f, 0);
    if (const gl::Program& c = mCentreDepth.get(); c.valid()) {
        gl::DebugGroup g("msaa centre depth (per sample)");
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_ALWAYS);
        glDepthMask(GL_TRUE);
        c.use();
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glDepthFunc(GL_LESS);
    }
    gl::DebugGroup g("msaa edge mask (stencil)");
    const gl::Program& p = mEdge.get();
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0xff);
    glStencilFunc(GL_ALWAYS, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    if (p.valid()) {
        p.use();
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    glBindVertexArray(0);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glDisable(GL_STENCIL_TEST);
    glEnable(GL_CULL_FACE);
}

void GBuffer::transparentPass(FrameContext& ctx, const gl::Program* program) {
    if (!ctx.settings.transparency || !ctx.scene.hasTransparent()) return;
    const gl::Program& p = program ? *program : mForward.get();
    if (!p.valid()) return;
    gl::DebugGroup g(program ? "transparent shading (tiled forward, the tile lists)" : "transparent shading (forward, all lights)");
    glBindFramebuffer(GL_FRAMEBUFFER, mTransparentFbo.id());
    restoreDefaultState();
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    p.use();
    ctx.scene.draw(DrawClass::Transparent, ctx.eye);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
}

}  // namespace tl
