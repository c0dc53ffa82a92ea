// DeferredRenderer (--renderer deferred): classic deferred shading with light volumes, the
// comparison point the tiled renderers are usually measured against. Differs from forward /
// tiled-* in that opaque surfaces are shaded after the fact from a G-buffer (GBuffer.h), so the
// cost is per lit sample instead of per fragment × light; differs from tiled-deferred in how
// lights find their pixels: here the rasterizer does it, per light, with a proxy volume.
//
//   1. g-buffer        opaque + alpha-masked surfaces (materialSurface()), timers.depth
//   2. msaa prepass    MSAA only: every sample's centre depth (the depth of the point forward
//                      shades: the covering triangle at the pixel centre) into the lighting
//                      depth buffer, then stencil 1 where a pixel's samples differ (Lauritzen 2010)
//   3. ambient         fullscreen, written once (shadeAmbient())
//   4. light volumes   one instanced draw of a proxy icosphere over the lights SSBO: back faces
//                      (front-face culling) with depth test GEQUAL against the (centre) depth
//                      and depth clamp, so a sample is lit iff the volume's far side lies behind
//                      it — also with the camera inside the volume or the volume crossing the far
//                      plane. Blended additively (ONE, ONE) into the RGBA16F hdr colour; each
//                      fragment rebuilds the Surface and calls shadeLight().
//   MSAA: steps 3 and 4 run twice: per pixel where stencil = 0 (all samples equal: shade once,
//   the result covers every sample) and per sample (gl_SampleID) where stencil = 1.
//   5. transparent     forward shading over ALL lights, blended (GBuffer::transparentPass):
//                      transparent surfaces cannot live in the G-buffer.
//   Steps 2-5 are timed together as timers.shading (transparent time is inside shading).
// Rounding: each light adds into RGBA16F (forward sums in fp32 and rounds once); the test
// (tests/gl/gl_deferred_test.cpp) checks the image stays within 1/255 of forward.
#pragma once
#include "GBuffer.h"
#include "Renderer.h"

namespace tl {

class DeferredRenderer final : public Renderer {
public:
    DeferredRenderer();
    const char* name() const override { return "deferred"; }
    void render(FrameContext& ctx) override;
    bool reloadShaders(bool force) override;
    std::string shaderErrors() const override;

private:
    enum Variant { Single = 0, MsPixel = 1, MsSample = 2, VariantCount = 3 };
    void lightingPass(FrameContext& ctx, Variant v, const glm::mat4& invViewProj);

    GBuffer mGBuffer;
    std::vector<LazyProgram> mAmbient, mLight;   // by Variant
    gl::Buffer mProxyVertices, mProxyIndices;
    gl::VertexArray mProxyVao;
    GLsizei mProxyIndexCount = 0;
};

}  // namespace tl
