#include "RenderTargets.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include "gpu_shared.h"

namespace tl {

void RenderTargets::ensure(int w, int h, int samples) {
    if (!mTonemap.valid() && mTonemap.name().empty()) {
        mTonemap = gl::Program("tonemap", {{GL_VERTEX_SHADER, "post/fullscreen.vert"}, {GL_FRAGMENT_SHADER, "post/tonemap.frag"}});
        mTonemap.build();
        mOverlayCount = gl::Program("overlay: lights per tile", {{GL_VERTEX_SHADER, "post/fullscreen.vert"}, {GL_FRAGMENT_SHADER, "post/overlay.frag"}},
                                    {{"TL_OVERLAY_SATURATION", "0"}});
        mOverlaySaturation = gl::Program("overlay: dropped lights per tile", {{GL_VERTEX_SHADER, "post/fullscreen.vert"}, {GL_FRAGMENT_SHADER, "post/overlay.frag"}},
                                         {{"TL_OVERLAY_SATURATION", "1"}});
        mOverlayWaste = gl::Program("overlay: wasted list entries", {{GL_VERTEX_SHADER, "post/fullscreen.vert"}, {GL_FRAGMENT_SHADER, "post/overlay.frag"}},
                                    {{"TL_OVERLAY_WASTE", "1"}});
        mWasteSingle = gl::Program("waste per tile", {{GL_COMPUTE_SHADER, "post/waste.comp"}}, {{"TL_MSAA", "0"}});
        mWasteMs = gl::Program("waste per tile (MSAA)", {{GL_COMPUTE_SHADER, "post/waste.comp"}}, {{"TL_MSAA", "1"}});
        mOverlayWaste.build();
        mWasteSingle.build();
        mWasteMs.build();
        mOverlayCount.build();
        mOverlaySaturation.build();
        mEmptyVao = gl::makeVertexArray("fullscreen VAO");
    }
    if (w == mWidth && h == mHeight && samples == mSamples) return;
    mWidth = w; mHeight = h; mSamples = samples;
    GLenum target = samples > 1 ? GL_TEXTURE_2D_MULTISAMPLE : GL_TEXTURE_2D;
    mHdrColor = gl::makeTexture(target, "hdr colour");
    mHdrDepth = gl::makeTexture(target, "hdr depth");
    if (samples > 1) {
        glTextureStorage2DMultisample(mHdrColor.id(), samples, GL_RGBA16F, w, h, GL_TRUE);
        glTextureStorage2DMultisample(mHdrDepth.id(), samples, GL_DEPTH_COMPONENT32F, w, h, GL_TRUE);
    } else {
        glTextureStorage2D(mHdrColor.id(), 1, GL_RGBA16F, w, h);
        glTextureStorage2D(mHdrDepth.id(), 1, GL_DEPTH_COMPONENT32F, w, h);
    }
    mHdrFbo = gl::makeFramebuffer("hdr FBO");
    glNamedFramebufferTexture(mHdrFbo.id(), GL_COLOR_ATTACHMENT0, mHdrColor.id(), 0);
    glNamedFramebufferTexture(mHdrFbo.id(), GL_DEPTH_ATTACHMENT, mHdrDepth.id(), 0);

    mResolvedColor = gl::makeTexture(GL_TEXTURE_2D, "resolved hdr colour");
    glTextureStorage2D(mResolvedColor.id(), 1, GL_RGBA16F, w, h);
    glTextureParameteri(mResolvedColor.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(mResolvedColor.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    mResolvedFbo = gl::makeFramebuffer("resolved FBO");
    glNamedFramebufferTexture(mResolvedFbo.id(), GL_COLOR_ATTACHMENT0, mResolvedColor.id(), 0);

    mLdrColor = gl::makeTexture(GL_TEXTURE_2D, "ldr colour (sRGB values)");
    glTextureStorage2D(mLdrColor.id(), 1, GL_RGBA8, w, h);
    mLdrFbo = gl::makeFramebuffer("ldr FBO");
    glNamedFramebufferTexture(mLdrFbo.id(), GL_COLOR_ATTACHMENT0, mLdrColor.id(), 0);
    for (GLuint fbo : {mHdrFbo.id(), mResolvedFbo.id(), mLdrFbo.id()})
        if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            bool oom = false;
            for (GLenum e = glGetError(), n = 0; e != GL_NO_ERROR && n < 16; e = glGetError(), ++n) oom |= e == GL_OUT_OF_MEMORY;
            throw std::runtime_error("cannot create the render targets (" + std::to_string(w) + "x" + std::to_string(h) + ", " +
                                     std::to_string(samples) + " samples): the framebuffer is incomplete" +
                                     (oom ? " (GL_OUT_OF_MEMORY: lower the resolution or the MSAA)" : ""));
        }
}

void RenderTargets::resolveAndTonemap(float exposure) {
    gl::DebugGroup g("resolve + tonemap");
    glBlitNamedFramebuffer(mHdrFbo.id(), mResolvedFbo.id(), 0, 0, mWidth, mHeight, 0, 0, mWidth, mHeight,
                           GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, mLdrFbo.id());
    glViewport(0, 0, mWidth, mHeight);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    if (mTonemap.valid()) {
        mTonemap.use();
        glProgramUniform1f(mTonemap.id(), 0, exposure);
        glBindTextureUnit(gpu::TL_TEX_HDR, mResolvedColor.id());
        glBindVertexArray(mEmptyVao.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
    }
}

void RenderTargets::drawOverlay(const std::string& kind, GLuint tileHeaders, GLuint frameUbo, float opacity, float scale, bool grid) {
    const gl::Program& p = kind == "saturation" ? mOverlaySaturation : kind == "waste" ? mOverlayWaste : mOverlayCount;
    if (!p.valid() || !tileHeaders) return;
    gl::DebugGroup g(kind == "saturation" ? "overlay: saturation" : "overlay: light count");
    glBindFramebuffer(GL_FRAMEBUFFER, mLdrFbo.id());
    glViewport(0, 0, mWidth, mHeight);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    p.use();
    glProgramUniform1f(p.id(), 0, opacity);
    glProgramUniform1f(p.id(), 1, scale);
    glProgramUniform1i(p.id(), 2, grid ? 1 : 0);
    glBindBufferBase(GL_UNIFORM_BUFFER, gpu::TL_UBO_FRAME, frameUbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::TL_SSBO_TILE_HEADERS, tileHeaders);
    glBindVertexArray(mEmptyVao.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glDisable(GL_BLEND);
}

std::pair<uint64_t, uint64_t> RenderTargets::computeWaste(GLuint headers, GLuint indices, GLuint lights, GLuint frameUbo,
                                                          const glm::mat4& invViewProj, uint32_t tilesX, uint32_t tilesY) {
    const gl::Program& p = mSamples > 1 ? mWasteMs : mWasteSingle;
    size_t tiles = size_t(tilesX) * tilesY;
    mWaste.reserve(tiles * 16);
    if (!p.valid() || !headers || !indices || !tiles) return {0, 0};
    gl::DebugGroup g("overlay: wasted list entries (compute)");
    p.use();
    glProgramUniformMatrix4fv(p.id(), 0, 1, GL_FALSE, &invViewProj[0][0]);
    glBindBufferBase(GL_UNIFORM_BUFFER, gpu::TL_UBO_FRAME, frameUbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::TL_SSBO_LIGHTS, lights);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::TL_SSBO_TILE_HEADERS, headers);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::TL_SSBO_TILE_INDICES, indices);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 7, mWaste.id());
    glBindTextureUnit(gpu::TL_TEX_DEPTH, mHdrDepth.id());
    glDispatchCompute(tilesX, tilesY, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<glm::uvec4> w(tiles);
    glGetNamedBufferSubData(mWaste.id(), 0, GLsizeiptr(tiles * 16), w.data());   // on demand: a stall is fine
    uint64_t wasted = 0, listed = 0;
    for (const glm::uvec4& v : w) { wasted += v.x; listed += v.y; }
    return {wasted, listed};
}

std::vector<uint8_t> RenderTargets::readLdr() const {
    std::vector<uint8_t> px(size_t(mWidth) * mHeight * 4), out(px.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTextureImage(mLdrColor.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(px.size()), px.data());
    size_t row = size_t(mWidth) * 4;
    for (int y = 0; y < mHeight; ++y) std::memcpy(&out[y * row], &px[(mHeight - 1 - y) * row], row);
    return out;
}

}  // namespace tl
