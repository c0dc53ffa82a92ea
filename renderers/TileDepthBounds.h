// TileDepthBounds: the per-tile depth bounds of --depth-bounds minmax|bitmask, shared by the
// renderers whose tile lists cull by depth (tiled-gpu, tiled-gpu-atomic, tiled-cpu's GPU
// refinement). After the depth pre-pass, tile_depth.comp reduces each tile's opaque depth
// samples (every sample with MSAA) to a view-distance range [zmin, zmax] and, for bitmask,
// Harada's 32-cell geometry mask over it: one uvec4(zmin bits, zmax bits, mask, 0) per tile in
// buffer(), bound at TL_SSBO_TILE_DEPTH for the cull / refine shaders' depthBoundsPassD.
// A tile without geometry gets an empty range (zmin > zmax).
#pragma once
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "Program.h"
#include "Renderer.h"
#include "TileGrid.h"

namespace tl {

class TileDepthBounds {
public:
    explicit TileDepthBounds(const std::string& owner);
    // Settings::depthBounds ("off" | "minmax" | "bitmask") as TL_DEPTHB_OFF / _MINMAX / _BITMASK.
    static uint32_t parseMode(const std::string& s);
    // Reduces `depthTexture` (window depth with the targets' sample count; 0 = the targets' own
    // depth buffer) per tile of `grid`; mode = TL_DEPTHB_MINMAX or TL_DEPTHB_BITMASK. Ends with
    // a shader-storage barrier. Without a good program the whole range is written instead (an
    // empty range would drop every light).
    void run(FrameContext& ctx, const binning::TileGrid& grid, uint32_t mode, GLuint depthTexture = 0);
    GLuint buffer() const { return mBuffer.id(); }   // always a valid buffer (16 bytes before run)
    size_t bytes() const { return mBytes; }
    // Synchronous readback (waits for the GPU) of the last run's (zmin, zmax) per tile.
    std::vector<glm::vec2> read(uint32_t tiles) const;
    bool reload(bool force);
    std::string errors() const { return mSS.lastError() + mMS.lastError(); }

private:
    gl::Program mSS, mMS;   // single-sampled / MSAA depth
    gl::Buffer mBuffer;
    size_t mBytes = 16;
    std::string mName;
};

}  // namespace tl
