// TiledDeferredRenderer (--renderer tiled-deferred): tiled deferred shading in one compute
// pass (Andersson 2009, "Parallel Graphics in Frostbite"; Lauritzen 2010). Shares the G-buffer,
// its geometry pass and the forward transparent pass with deferred (GBuffer.h); differs from it
// in how lights find their pixels: instead of rasterizing a volume per light (one blended
// RGBA16F write per light and sample), one 16 x 16 workgroup per tile culls the lights against
// the tile's frustum and min/max depth (from the G-buffer, in shared memory), shades each
// sample once with all of its lights in fp32 and writes it once. Differs from tiled-cpu /
// tiled-gpu in that no tile list outlives the pass (nothing to upload, store or overlay: it
// reports no tile headers) and the cull uses the tile's real depth range.
//   shaders/deferred/tiled_deferred.comp has the details; the tile size is fixed at 16 (the
//   tile_size setting does not apply), lights are culled in batches so no tile ever drops one.
//
//   1. g-buffer                 timers.depth
//   2. cull + shade (compute)   timers.shading, writes the hdr colour as an rgba16f image
//   3. transparent              forward over ALL lights, blended (inside timers.shading)
// MSAA: the compute pass reads the multisample G-buffer per sample and writes the hdr colour
// through image2DMS, shading once per pixel where all samples are equal and per sample
// elsewhere. Where the driver cannot store to multisample images (GL_MAX_IMAGE_SAMPLES below
// the sample count), the renderer refuses: it leaves the hdr colour cleared to black and
// reports why in shaderErrors() (the UI and --headless show it), rather than render something else.
#pragma once
#include "GBuffer.h"
#include "Renderer.h"

namespace tl {

class TiledDeferredRenderer final : public Renderer {
public:
    TiledDeferredRenderer();
    const char* name() const override { return "tiled-deferred"; }
    void render(FrameContext& ctx) override;
    bool reloadShaders(bool force) override;
    std::string shaderErrors() const override;

private:
    GBuffer mGBuffer;
    LazyProgram mCullShade, mCullShadeMs;
    GLint mMaxImageSamples = 0;
    std::string mNotice;          // why the last frame was refused, empty when it rendered
    bool mNoticePrinted = false;
};

}  // namespace tl
