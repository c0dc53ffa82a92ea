// TiledAutoRenderer: the tiler comparison and the thesis's last proposal, switching CPU and
// GPU tiling at run time.
//   --renderer tiled-cpu|tiled-gpu --compare-tilers 1   shade with the named tiler, and build
//        the lists with the other one too every frame (a shadow run), so cpu_tiling_ms and
//        gpu_tiling_ms are both measured on the same frames
//   --renderer tiled-auto   both run every frame; shading uses whichever measured faster
//        over the last second (CPU: binning + upload; GPU: the culling dispatches), switching
//        only when the other is faster by more than 10% for a whole second (hysteresis); every
//        switch is recorded (FrameStats::activeTiler, the graph marks it)
// It owns one TiledCpuRenderer and one TiledGpuRenderer and adds no passes of its own.
#pragma once
#include <deque>

#include "TiledCpuRenderer.h"
#include "TiledGpuRenderer.h"

namespace tl {

class TiledAutoRenderer final : public Renderer {
public:
    enum class Policy { FixedCpu, FixedGpu, Auto };
    explicit TiledAutoRenderer(Policy policy);
    const char* name() const override;
    void render(FrameContext& ctx) override;
    bool reloadShaders(bool force) override;
    std::string shaderErrors() const override;
    const binning::TileLists* tileLists() const override;
    GLuint tileHeaderBuffer() const override;
    GLuint tileIndexBuffer() const override { return mUseGpu ? mGpu.tileIndexBuffer() : mCpu.tileIndexBuffer(); }
    std::vector<glm::vec2> tileDepthBounds() const override;
    bool usingGpu() const { return mUseGpu; }
    const std::vector<uint64_t>& switchFrames() const { return mSwitches; }

private:
    void decide(uint64_t frame);

    Policy mPolicy;
    TiledCpuRenderer mCpu;
    TiledGpuRenderer mGpu{TiledGpuRenderer::Mode::Ordered};
    bool mUseGpu;
    struct Sample { double cpuMs, gpuMs; };
    std::deque<Sample> mWindow;   // the last ~second of frames
    uint64_t mLastSwitch = 0;
    std::vector<uint64_t> mSwitches;
};

}  // namespace tl
