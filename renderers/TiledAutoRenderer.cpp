#include "TiledAutoRenderer.h"

#include <cmath>

namespace tl {

static constexpr size_t WINDOW_FRAMES = 60;   // "the last second" at 60 Hz; headless runs step 1/60 s
static constexpr double HYSTERESIS = 1.10;    // the other tiler must be 10% faster

TiledAutoRenderer::TiledAutoRenderer(Policy p) : mPolicy(p), mUseGpu(p != Policy::FixedCpu) { mCpu.setTimeRefinement(false); }

const char* TiledAutoRenderer::name() const {
    switch (mPolicy) {
        case Policy::FixedCpu: return "tiled-cpu";
        case Policy::FixedGpu: return "tiled-gpu";
        default: return "tiled-auto";
    }
}

bool TiledAutoRenderer::reloadShaders(bool force) {
    bool a = mCpu.reloadShaders(force);
    bool b = mGpu.reloadShaders(force);
    return a || b;
}

std::string TiledAutoRenderer::shaderErrors() const { return mCpu.shaderErrors() + mGpu.shaderErrors(); }

const binning::TileLists* TiledAutoRenderer::tileLists() const { return mUseGpu ? mGpu.tileLists() : mCpu.tileLists(); }
GLuint TiledAutoRenderer::tileHeaderBuffer() const { return mUseGpu ? mGpu.tileHeaderBuffer() : mCpu.tileHeaderBuffer(); }
std::vector<glm::vec2> TiledAutoRenderer::tileDepthBounds() const { return mUseGpu ? mGpu.tileDepthBounds() : mCpu.tileDepthBounds(); }

void TiledAutoRenderer::decide(uint64_t frame) {
    if (mPolicy != Policy::Auto || mWindow.size() < WINDOW_FRAMES || frame - mLastSwitch < WINDOW_FRAMES) return;
    double cpu = 0, gpu = 0;
    for (const Sample& s : mWindow) { cpu += s.cpuMs; gpu += s.gpuMs; }
    bool switchToGpu = !mUseGpu && gpu * HYSTERESIS < cpu;
    bool switchToCpu = mUseGpu && cpu * HYSTERESIS < gpu;
    if (switchToGpu || switchToCpu) {
        mUseGpu = !mUseGpu;
        mLastSwitch = frame;
        mSwitches.push_back(frame);
    }
}

void TiledAutoRenderer::render(FrameContext& ctx) {
    gl::DebugGroup g(name());
    if (mUseGpu) {
        mCpu.binOnly(ctx);                 // shadow: CPU binning, timed
        double cpuMs = ctx.stats.cpuTilingMs;
        mGpu.render(ctx);                  // active: GPU culling + shading (its stats win)
        ctx.stats.cpuTilingMs = cpuMs;
    } else {
        mCpu.render(ctx);                  // active: CPU binning + upload + shading
        // (the shadow's delayed stats readback would overwrite the shaded lists' stats)
        const FrameStats active = ctx.stats;
        mGpu.cullOnly(ctx);                // shadow: GPU culling, timed
        ctx.stats.visibleLights = active.visibleLights;
        ctx.stats.maxTileLights = active.maxTileLights;
        ctx.stats.meanTileLights = active.meanTileLights;
        ctx.stats.saturatedTiles = active.saturatedTiles;
        ctx.stats.droppedRefs = active.droppedRefs;
    }
    ctx.stats.activeTiler = mUseGpu ? 1.0 : 0.0;
    // GPU timings arrive a few frames late: compare with the latest finished one.
    double gpuMs = ctx.timers.tiling.latestMs();
    double cpuMs = ctx.stats.cpuTilingMs + (std::isnan(ctx.stats.uploadMs) ? 0.0 : ctx.stats.uploadMs);
    if (!std::isnan(gpuMs) && !std::isnan(cpuMs)) {
        mWindow.push_back({cpuMs, gpuMs});
        if (mWindow.size() > WINDOW_FRAMES) mWindow.pop_front();
    }
    decide(ctx.frameIndex);
}

}  // namespace tl
