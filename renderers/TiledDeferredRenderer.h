// TiledDeferredRenderer (--renderer tiled-deferred): tiled deferred shading in one compute
// pass (Andersson 2009, "Parallel Graphics in Frostbite"; Lauritzen 2010). Shares the G-buffer,
// its geometry pass and the forward transparent pass with deferred (GBuffer.h); differs from it
// in how lights find their pixels: instead of rasterizing a volume per light (one blended
// RGBA16F write per light and sample), one 16 x 16 workgroup per tile culls the lights against
// the tile's frustum and min/max depth (from the G-buffer, in shared memory), shades each
// sample once with all of its lights in fp32 and writes it once. The candidates per tile come
// from tiled-gpu's culling (an inner TiledGpuRenderer, cullOnly: 16 px tiles, unbounded lists;
// one or two levels, so 1M lights cost coarse tiles x lights, not tiles x lights; depth_bounds off:
// from the light rects; minmax / bitmask: also culled by each tile's depth range in the G-buffer
// depth, so far fewer candidates per tile; after the geometry pass when depth bounds are on or
// the scene draws transparent surfaces, else before it); transparent surfaces get a second set,
// culled by their own depth range per tile (TiledGpuRenderer.h), whatever depth_bounds says;
// the compute pass then tests its tile's candidates against the tile's frustum and real depth range
// (from the G-buffer) and shades. A tile whose candidate list ran past the list capacity (the
// capacity grows from a delayed readback) tests all lights instead, so no light is ever lost.
//   shaders/deferred/tiled_deferred.comp has the details; the tile size is fixed at 16 (the
//   tile_size, tile_depth and overflow settings do not apply; depth_bounds does, to the
//   candidates); the count overlay and --dump-tiles show the candidate lists.
//
//   1. candidate lists          timers.tiling (tile_lights / tile_cull compute passes)
//   2. g-buffer                 timers.depth (depth bounds or transparency on: before 1, which reads its depth)
//   3. cull + shade (compute)   timers.shading, writes the hdr colour as an rgba16f image (the opaque set)
//   4. transparent              tiled forward over the candidates' transparent set (their own depth
//                               range; without the range programs and depth bounds: the opaque set), blended, inside
//                               timers.shading; an overflowed list: all lights for that tile
// MSAA: the compute pass reads the multisample G-buffer per sample and writes the hdr colour
// through image2DMS, shading once per pixel where all samples are equal and per sample
// elsewhere. Where the driver cannot store to multisample images (GL_MAX_IMAGE_SAMPLES below
// the sample count), the renderer refuses: it leaves the hdr colour cleared to black and
// reports why in shaderErrors() (the UI and --headless show it), rather than render something else.
#pragma once
#include "GBuffer.h"
#include "Renderer.h"
#include "TiledGpuRenderer.h"

namespace tl {

class TiledDeferredRenderer final : public Renderer {
public:
    TiledDeferredRenderer();
    const char* name() const override { return "tiled-deferred"; }
    void render(FrameContext& ctx) override;
    bool reloadShaders(bool force) override;
    std::string shaderErrors() const override;
    const binning::TileLists* tileLists() const override { return mCandidates.tileLists(); }
    GLuint tileHeaderBuffer() const override { return mCandidates.tileHeaderBuffer(); }
    GLuint tileIndexBuffer() const override { return mCandidates.tileIndexBuffer(); }
    TiledGpuRenderer& candidates() { return mCandidates; }   // tests: thresholds, guards

private:
    TiledGpuRenderer mCandidates{TiledGpuRenderer::Mode::Ordered};
    GBuffer mGBuffer;
    LazyProgram mCullShade, mCullShadeMs, mTransparentShade;
    GLint mMaxImageSamples = 0;
    std::string mNotice;          // why the last frame was refused, empty when it rendered
    bool mNoticePrinted = false;
};

}  // namespace tl
