// TiledCpuRenderer (--renderer tiled-cpu): tiled forward shading with tile light lists
// built on the CPU by the GL-free binning core (renderers/binning) and uploaded every
// frame — the thesis's chapter 7. Differs from forward only in the light loop (each
// fragment walks its tile's list); differs from the GPU tilers only in who builds the
// lists. Layouts (--cpu-layout):
//   texture3d  the thesis's integer 3D texture (layer 0 count, layers 1..D indices),
//              16-bit indices below 65536 lights, depth bounded by GL_MAX_3D_TEXTURE_SIZE
//   compact    per-tile (offset, count, dropped) headers + one packed index list (SSBOs):
//              only the stored refs travel, however large the tile depth
// Upload: buffers/textures are invalidated then rewritten (the driver renames storage
// in flight, so the CPU never waits for the GPU); bytes and time are recorded.
#pragma once
#include "CpuBinner.h"
#include "Renderer.h"
#include "ScenePasses.h"

namespace tl {

class TiledCpuRenderer final : public Renderer {
public:
    TiledCpuRenderer();
    const char* name() const override { return "tiled-cpu"; }
    void render(FrameContext& ctx) override;
    bool reloadShaders(bool force) override;
    std::string shaderErrors() const override;
    const binning::TileLists* tileLists() const override { return &mLists; }
    GLuint tileHeaderBuffer() const override;
    GLuint tileIndexBuffer() const override { return mLastTex3d ? 0 : mIndices.id(); }

    // Only the CPU binning (timed into cpu_tiling_ms), no upload, no shading: the shadow run
    // of the tiler comparison (TiledAutoRenderer).
    void binOnly(FrameContext& ctx) { binLights(ctx); }

private:
    void binLights(FrameContext& ctx);
    void uploadCompact(FrameContext& ctx);
    void uploadTexture3d(FrameContext& ctx);
    void uploadHeadersOnly();

    ScenePasses mPasses;
    gl::Program mShadeCompact, mShadeTex3d;
    binning::CpuBinner mBinner;
    binning::TileLists mLists;
    // compact layout
    gl::DynamicBuffer mHeaders{"tile headers (CPU lists)"};
    gl::DynamicBuffer mIndices{"tile light indices (CPU lists)"};
    std::vector<gpu::GpuTileHeader> mHeaderData;
    std::vector<uint32_t> mPacked;
    // texture3d layout
    gl::Texture mTex3d;
    int mTexW = 0, mTexH = 0, mTexD = 0;
    bool mTex16 = true;
    std::vector<uint16_t> mTex16Data;
    std::vector<uint32_t> mTex32Data;
    GLint mMax3d = 2048;
    bool mLastTex3d = false;
};

}  // namespace tl
