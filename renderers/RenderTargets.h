// RenderTargets: the offscreen framebuffers every renderer draws into.
//   hdr      RGBA16F colour + DEPTH32F, MSAA when samples > 1 (the scene passes)
//   resolved RGBA16F single-sample (MSAA resolve; input of tone mapping)
//   ldr      RGBA8 holding sRGB-encoded values (the final image: PNG, window blit)
// Re-created when the size or sample count changes.
#pragma once
#include "GlUtil.h"
#include "Program.h"

#include <string>
#include <utility>

#include <glm/glm.hpp>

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
    // Computes per-tile wasted list entries (waste.comp) into an internal buffer and returns
    // (wasted, listed) summed over the tiles; drawOverlay("waste", wasteBuffer(), ...) shows it.
    std::pair<uint64_t, uint64_t> computeWaste(GLuint headers, GLuint indices, GLuint lights, GLuint frameUbo,
                                               const glm::mat4& invViewProj, uint32_t tilesX, uint32_t tilesY);
    GLuint wasteBuffer() const { return mWaste.id(); }
    // Reads the final image, top row first, RGBA8.
    std::vector<uint8_t> readLdr() const;
    bool reloadShaders() { return mTonemap.reloadIfChanged(); }
    const gl::Program& tonemapProgram() const { return mTonemap; }

private:
    int mWidth = 0, mHeight = 0, mSamples = 0;
    gl::Framebuffer mHdrFbo, mResolvedFbo, mLdrFbo;
    gl::Texture mHdrColor, mHdrDepth, mResolvedColor, mLdrColor;
    gl::VertexArray mEmptyVao;
    gl::Program mTonemap, mOverlayCount, mOverlaySaturation, mOverlayWaste, mWasteSingle, mWasteMs;
    gl::DynamicBuffer mWaste{"waste per tile (overlay)"};
};

}  // namespace tl
