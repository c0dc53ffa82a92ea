// GBuffer: what the two deferred renderers (deferred, tiled-deferred) share —
//   the G-buffer (per sample when MSAA > 1):
//     0 RGBA16F  albedo.rgb (linear), specular
//     1 RG16     octahedral normal
//     2 RG32F    window depth at the pixel centre (gl_FragCoord.z), shininess
//     DEPTH32F_STENCIL8  depth test of the geometry pass (and of the transparent pass)
//     MSAA only: lighting DEPTH32F_STENCIL8 — every sample's centre depth (see
//                centre_depth.frag), the light volumes' depth test; stencil = edge mask
//   and its passes:
//     geometry pass   opaque + alpha-masked surfaces through materialSurface()
//                     (shaders/deferred/gbuffer.frag); timed as ctx.timers.depth
//     msaa prepass    MSAA only: centre depths into the lighting depth (centre_depth.frag),
//                     then stencil 1 where a pixel's samples differ (edge_mask.frag)
//     transparent     forward shading over ALL lights (forward/forward.frag; tiled-deferred passes its
//                     tiled forward program over its candidate lists instead), blended back to
//                     front, depth-tested against the G-buffer depth: transparent surfaces
//                     cannot live in a G-buffer (one surface per sample). The caller times it
//                     inside ctx.timers.shading.
// Precision: every field keeps enough bits that the lighting passes rebuild the Surface forward
// shaded to well within 1/255 of the final image (see gbuffer_read.glsl / gbuffer_pack.glsl;
// albedo is RGBA16F, not RGBA8: the filtered, sRGB-decoded texture value is not an 8-bit value).
//
// The lighting FBO (the hdr colour of RenderTargets + the lighting depth-stencil; at MSAA 1
// the G-buffer depth, which then is the centre depth) is where the lighting passes draw; the
// transparent FBO (hdr colour + G-buffer depth) where the transparent pass does. The hdr depth attachment of RenderTargets is cleared
// but not written by the deferred renderers (nothing after the renderer reads it).
#pragma once
#include <glm/glm.hpp>

#include "Program.h"
#include "Renderer.h"
#include "ScenePasses.h"

namespace tl {

// A program compiled on first use: the deferred renderers keep permutations for MSAA 1 and
// MSAA > 1 but compile only the ones a frame needs.
class LazyProgram {
public:
    LazyProgram(std::string name, std::vector<gl::StageFile> stages, gl::Defines defines = {})
        : mProgram(std::move(name), std::move(stages), std::move(defines)) {}
    const gl::Program& get() {
        if (!mBuilt) { mProgram.build(); mBuilt = true; }
        return mProgram;
    }
    bool reload(bool force) {
        if (!mBuilt) return false;
        if (force) { mProgram.build(); return true; }
        return mProgram.reloadIfChanged();
    }
    std::string error() const { return mBuilt && !mProgram.lastError().empty() ? mProgram.lastError() + "\n" : ""; }

private:
    gl::Program mProgram;
    bool mBuilt = false;
};

class GBuffer {
public:
    GBuffer();
    // (Re)creates the textures for the targets' size / sample count; attaches the targets'
    // hdr colour to the lighting FBO (every frame: RenderTargets may have re-created it).
    void ensure(const RenderTargets& targets);
    void geometryPass(FrameContext& ctx);
    void msaaPrepass(FrameContext& ctx);
    // Forward over all lights, or `program` (tiled-deferred: tiled forward over the tile lists it
    // bound) when given.
    void transparentPass(FrameContext& ctx, const gl::Program* program = nullptr);
    // Binds the three G-buffer textures to TL_TEX_GBUFFER_*.
    void bindTextures() const;
    GLuint lightingFbo() const { return mLightFbo.id(); }
    GLuint hdrColor() const { return mHdrColor; }
    GLuint depthTexture() const { return mDepthStencil.id(); }   // the geometry pass's depth (window z)
    int samples() const { return mSamples; }
    bool reload(bool force);
    std::string errors() const;

private:
    int mWidth = 0, mHeight = 0, mSamples = 0;
    GLuint mHdrColor = 0;
    LazyProgram mGeometry, mCentreDepth, mEdge, mForward;
    gl::Texture mAlbedoSpec, mNormal, mDepthShininess, mDepthStencil, mLightDepth;
    gl::Framebuffer mGFbo, mLightFbo, mTransparentFbo;
    gl::VertexArray mEmptyVao;
};

// inverse(proj * view) in double precision (the lighting shaders' TL_LOC_INV_VIEW_PROJ).
glm::mat4 inverseViewProj(const FrameContext& ctx);
// The colour texture attached to the targets' hdr FBO.
GLuint hdrColorTexture(const RenderTargets& targets);
// Puts back the GL state the other passes assume (no blend/stencil/depth clamp, back-face
// culling mode, depth LESS with writes, all colour channels).
void restoreDefaultState();

}  // namespace tl
