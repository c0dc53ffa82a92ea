// TiledCpuRenderer (--renderer tiled-cpu): tiled forward shading with tile light lists
// built on the CPU by the GL-free binning core (renderers/binning) and uploaded every
// frame — the thesis's chapter 7. Differs from forward only in the light loop (each
// fragment walks its tile's list); differs from the GPU tilers only in who builds the
// lists. Layouts (--cpu-layout):
//   texture3d  the thesis's integer 3D texture (layer 0 count, layers 1..D indices),
//              16-bit indices below 65536 lights, depth bounded by GL_MAX_3D_TEXTURE_SIZE
//   compact    per-tile (offset, count, dropped) headers + one packed index list (SSBOs):
//              only the stored refs travel, however large the tile depth
// Upload: through persistently mapped staging rings (gl::UploadRing, 3 frames deep): the compact
// lists are packed straight into the staging memory and copied on the GPU into the lists'
// buffers, the 3D texture is uploaded from its staging slot as a pixel-unpack buffer. The CPU
// waits only when the GPU is 3 frames behind (upload_wait_ms, not counted in upload_ms); bytes
// and time are recorded.
// Depth bounds (--depth-bounds minmax|bitmask; the thesis's future work "min/max depth culling
// per tile"): the CPU cannot see this frame's depth buffer, so it bins by the light rects as
// always; after the depth pre-pass the GPU reduces each tile's depth (TileDepthBounds, as
// tiled-gpu) and tile_refine.comp shortens each uploaded list to the lights that pass the same
// depth test as tiled-gpu's (order kept, at the same offsets), so the light loop walks fewer
// lights. The refined lists are compact whatever --cpu-layout says (the refinement reads the
// compact upload; texture3d is not uploaded then) and are for opaque surfaces: the transparent
// draws read the CPU lists as uploaded. Timed into gpu_tiling_ms; the stats (mean / max tile
// lights, saturation) stay the CPU lists', the overlays and tileLists() show the refined ones.
// The tile depth caps the CPU lists, before the depth test (tiled-gpu caps after it): the CPU
// lists stay bounded (tiles x depth), and what they drop is reported as dropped.
// Importance (--overflow importance): the binning scores a light 0 in a tile whose surfaces its
// depth interval misses, by the tile depth ranges of the newest frame the GPU has finished (the
// refinement's, or a min/max pass of their own, copied into a ReadbackRing: never a stall), with
// transparency widened per tile to the transparent geometry that may show there (its boxes in
// this frame's view). Until the first readback arrives (1-3 frames), after a change of grid or
// scene, or when no readback was issued in the last 4 frames, it has none.
#pragma once
#include "CpuBinner.h"
#include "Renderer.h"
#include "ScenePasses.h"
#include "TileDepthBounds.h"

namespace tl {

class TiledCpuRenderer final : public Renderer {
public:
    TiledCpuRenderer();
    const char* name() const override { return "tiled-cpu"; }
    void render(FrameContext& ctx) override;
    bool reloadShaders(bool force) override;
    std::string shaderErrors() const override;
    // The lists the opaque surfaces were shaded with: the CPU's, or with depth bounds the
    // refined ones (a synchronous readback, waits for the GPU).
    const binning::TileLists* tileLists() const override;
    GLuint tileHeaderBuffer() const override;
    GLuint tileIndexBuffer() const override;
    std::vector<glm::vec2> tileDepthBounds() const override;
    // The thesis layout's 3D texture (cpu_layout texture3d; 0 before its first upload) and its
    // depth in layers: layer 0 the counts, 1..count the ids. For tests.
    GLuint listTexture() const { return mTex3d.id(); }
    int listTextureLayers() const { return mTexD; }

    // Only the CPU binning (timed into cpu_tiling_ms), no upload, no shading: the shadow run
    // of the tiler comparison (TiledAutoRenderer).
    void binOnly(FrameContext& ctx) { binLights(ctx); }
    // Importance with transparency: each tile's view-distance range (zmin > zmax: empty) widened
    // to the hull with every transparent box (GpuScene::transparentBoxes) that may show in it.
    static void widenForTransparent(std::span<glm::vec2> ranges, std::span<const Aabb> boxes, const glm::mat4& view,
                                    const glm::mat4& proj, const binning::TileGrid& grid);
    // Whether the depth-bounds refinement is timed into gpu_tiling_ms (off under
    // TiledAutoRenderer, whose GPU shadow tiler owns that timer).
    void setTimeRefinement(bool on) { mTimeRefinement = on; }

private:
    void binLights(FrameContext& ctx);
    void uploadCompact(FrameContext& ctx);
    void uploadTexture3d(FrameContext& ctx, bool headersToo);
    size_t uploadHeadersOnly(double& waitMs);   // bytes uploaded; waitMs: the staging wait
    void refine(FrameContext& ctx, uint32_t depthMode);
    // Importance: the newest finished readback's tile depth ranges, widened for transparent surfaces.
    std::span<const glm::vec2> lastTileDepth(const FrameContext& ctx, const binning::TileGrid& grid);
    void readBackTileDepth(FrameContext& ctx, bool refined);

    ScenePasses mPasses;
    gl::Program mShadeCompact, mShadeTex3d;
    binning::CpuBinner mBinner;
    binning::TileLists mLists;
    // compact layout
    gl::DynamicBuffer mHeaders{"tile headers (CPU lists)"};
    gl::DynamicBuffer mIndices{"tile light indices (CPU lists)"};
    size_t mPackedRefs = 0;   // refs in mIndices (the refined lists get as many slots)
    // texture3d layout
    gl::Texture mTex3d;
    int mTexW = 0, mTexH = 0, mTexD = 0;
    bool mTex16 = true;
    std::vector<uint16_t> mTex16Data;
    std::vector<uint32_t> mTex32Data;
    gl::UploadRing mTexStaging{"tile lists 3D texture (staging)"};
    GLint mMax3d = 2048;
    bool mLastTex3d = false;
    // depth bounds: the per-tile depth, the refinement and its lists (same offsets as mHeaders')
    TileDepthBounds mTileDepth{"tiled-cpu"};
    gl::Program mRefine;
    gl::Buffer mRefinedHeaders, mRefinedIndices;
    size_t mRefinedHeaderBytes = 0, mRefinedIndexBytes = 0;
    bool mLastRefined = false;
    bool mTimeRefinement = true;   // the last frame shaded its opaque surfaces with refined lists
    mutable binning::TileLists mRefinedLists;   // tileLists()' readback of them
    mutable bool mRefinedListsValid = false;
    // importance: tile depth ranges read back a few frames late (tags: tilesX, tilesY, S, W)
    gl::ReadbackRing mDepthReadback{"tiled-cpu: tile depth ranges readback (importance)"};
    std::vector<glm::vec2> mOpaqueDepth, mBinDepth;
    gl::ReadbackRing::Tags mOpaqueDepthTags{};
    uint64_t mDepthIssuedFrame = 0;        // the frame of the last readback issued,
    const GpuScene* mDepthScene = nullptr; //   and its scene
};

}  // namespace tl
