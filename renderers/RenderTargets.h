// RenderTargets: the offscreen framebuffers every renderer draws into.
//   hdr      RGBA16F colour + DEPTH32F, MSAA when samples > 1 (the scene passes)
//   resolved RGBA16F single-sample (MSAA resolve; input of tone mapping)
//   ldr      RGBA8 holding sRGB-encoded values (the final image: PNG, window blit)
// Re-created when the size or sample count changes.
#pragma once
#include "GlUtil.h"
#include "Program.h"

#include <string>

namespace tl {

class RenderTargets {
public:
    void ensure(int width, int height, int samples);
    int width() const { return mWidth; }
    int height() const { return mHeight; }
    int samples() const { return mSamples; }
    GLuint hdrFbo() const { return mHdrFbo.id(); }
    GLuint hdrDepth() const { return mHdrDepth.id(); }
    GLuint ldrFbo() const { return mLdrFbo.id(); }
    GLuint ldrColor() const { return mLdrColor.id(); }

    // Resolves MSAA (if any) and tone maps hdr -> ldr.
    void resolveAndTonemap(float exposure);
    // Draws a per-tile heatmap ("count" or "saturation") over the final image.
    void drawOverlay(const std::string& kind, GLuint tileHeaders, GLuint frameUbo, float opacity, float scale, bool grid);
    // Reads the final image, top row first, RGBA8.
    std::vector<uint8_t> readLdr() const;
    bool reloadShaders() { return mTonemap.reloadIfChanged(); }
    const gl::Program& tonemapProgram() const { return mTonemap; }

private:
    int mWidth = 0, mHeight = 0, mSamples = 0;
    gl::Framebuffer mHdrFbo, mResolvedFbo, mLdrFbo;
    gl::Texture mHdrColor, mHdrDepth, mResolvedColor, mLdrColor;
    gl::VertexArray mEmptyVao;
    gl::Program mTonemap, mOverlayCount, mOverlaySaturation;
};

}  // namespace tl
