#include "TileDepthBounds.h"

#include "gpu_shared.h"
#include "../shaders/tiled/tile_cull_shared.h"

namespace tl {

using namespace gpu;

TileDepthBounds::TileDepthBounds(const std::string& owner)
    : mSS("tile depth bounds", {{GL_COMPUTE_SHADER, "tiled/tile_depth.comp"}}, {{"TL_DEPTH_MSAA", "0"}}),
      mMS("tile depth bounds (MSAA)", {{GL_COMPUTE_SHADER, "tiled/tile_depth.comp"}}, {{"TL_DEPTH_MSAA", "1"}}),
      mName(owner + ": tile depth bounds") {
    mSS.build();
    mMS.build();
    mBuffer = gl::makeBuffer(mName, 16, nullptr, 0);
}

uint32_t TileDepthBounds::parseMode(const std::string& s) {
    if (s == "minmax") return TL_DEPTHB_MINMAX;
    if (s == "bitmask") return TL_DEPTHB_BITMASK;
    return TL_DEPTHB_OFF;
}

bool TileDepthBounds::reload(bool force) {
    if (force) {
        mSS.build();
        mMS.build();
        return true;
    }
    bool r = mSS.reloadIfChanged();
    r |= mMS.reloadIfChanged();
    return r;
}

void TileDepthBounds::run(FrameContext& ctx, const binning::TileGrid& grid, uint32_t mode, GLuint depthTexture) {
    gl::DebugGroup g(mode == TL_DEPTHB_BITMASK ? "tile depth bounds (min/max + 32-cell mask)" : "tile depth bounds (min/max)");
    gl::growBuffer(mBuffer, mBytes, size_t(grid.tileCount()) * 16, mName);
    const gl::Program& p = ctx.targets.samples() > 1 ? mMS : mSS;
    if (!p.valid()) {
        const uint32_t full[4] = {0u, 0x7f7fffffu, 0xffffffffu, 0u};
        glClearNamedBufferSubData(mBuffer.id(), GL_RGBA32UI, 0, GLsizeiptr(grid.tileCount()) * 16, GL_RGBA_INTEGER,
                                  GL_UNSIGNED_INT, full);
        return;
    }
    glBindTextureUnit(TL_TEX_DEPTH, depthTexture ? depthTexture : ctx.targets.hdrDepth());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_TILE_DEPTH, mBuffer.id());
    gl::setUniform(p.id(), "uDepthMode", mode);
    p.use();
    glDispatchCompute(grid.tilesX, grid.tilesY, 1);
    glBindTextureUnit(TL_TEX_DEPTH, 0);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
}

std::vector<glm::vec2> TileDepthBounds::read(uint32_t tiles) const {
    if (size_t(tiles) * 16 > mBytes) return {};
    std::vector<glm::vec4> d(tiles);
    glGetNamedBufferSubData(mBuffer.id(), 0, GLsizeiptr(d.size() * 16), d.data());
    std::vector<glm::vec2> out(d.size());
    for (size_t t = 0; t < d.size(); ++t) out[t] = glm::vec2(d[t].x, d[t].y);
    return out;
}

}  // namespace tl
