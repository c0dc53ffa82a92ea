// Lab: the state of one running lab — scene, lights, camera, renderer, targets — and
// the frame loop body shared by the window and --headless. It owns no context: the
// caller makes one current (EGL or GLFW) before constructing it.
//
// Frame data flow (docs/ARCHITECTURE.md has the picture):
//   Settings ─► sync() (reload scene / lights / renderer when their settings change)
//   lights (CPU, animated) ─► GpuLight SSBO       camera ─► GpuFrame UBO
//   renderer.render(): [CPU or GPU tiling] ─► depth pre-pass ─► shading ─► hdr FBO
//   resolve + tonemap ─► ldr FBO ─► PNG / window blit
//   timer queries (read back a few frames late) + CPU timings ─► FrameStats history
#pragma once
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "Camera.h"
#include "Exporters.h"
#include "GpuScene.h"
#include "LightGenerator.h"
#include "Renderer.h"
#include "RenderTargets.h"
#include "SceneData.h"
#include "Settings.h"

namespace tl {

// What this GL implementation (the current context) cannot allocate, checked before anything is
// made (otherwise the render targets come out incomplete): the MSAA count of the multisampled
// float colour / depth textures every renderer uses, and the texture size. "" or the reason.
std::string checkGpuLimits(const Settings& s);

class Lab {
public:
    Lab();
    ~Lab();

    // Applies new settings: loads the scene, regenerates lights, switches renderer as
    // needed. On failure (broken glTF, unknown renderer) returns the message and keeps
    // the previous state for that part; the rest of the settings still apply.
    std::string apply(const Settings& s);
    const Settings& settings() const { return mSettings; }

    // Tests and tools: replace the scene / the lights directly (settings.scene is kept as a label).
    void useScene(std::unique_ptr<SceneData> scene);
    void useLights(std::vector<Light> lights);
    // Saves the current camera as a bookmark of the scene (replaces one of the same name).
    void saveBookmark(const std::string& name);

    // Renders one frame into targets().ldr. dt = seconds since the last frame.
    void frame(double dt);
    // Waits for the GPU and fills every outstanding timer result.
    void finishTimings();

    Camera& camera() { return mCamera; }
    const SceneData& scene() const { return *mScene; }
    Renderer& renderer() { return *mRenderer; }
    RenderTargets& targets() { return mTargets; }
    const std::vector<FrameRecord>& history() const { return mHistory; }
    const std::vector<glm::vec4>& lightsWorld() const { return mLightsWorld; }
    const std::vector<float>& lightPower() const { return mLightPower; }   // gpu::tl_lightPower per light
    glm::mat4 viewMatrix() const;
    glm::mat4 projMatrix() const;
    std::string reloadShaders(bool force);   // returns the current compile errors ("" = all good)
    std::string shaderErrors() const;
    std::string writeTileDump(const std::string& path) const;
    std::string writeClusterDump(const std::string& path) const;
    TileDumpInfo dumpInfo() const;   // renderer, bounds, overflow, view, proj, lights of the frame
    uint64_t frameIndex() const { return mFrame; }

private:
    std::string loadScene(const Settings& s);
    void regenerateLights();
    void uploadLights();
    void collectTimers();
    void errorOverlay(FrameStats& stats, const glm::mat4& view, const glm::mat4& proj);
    FrameStats* statsOf(uint64_t frame);

    Settings mSettings;
    bool mFirst = true;
    std::unique_ptr<SceneData> mScene;
    std::unique_ptr<GpuScene> mGpuScene;
    std::vector<Light> mLights;
    std::vector<glm::vec4> mLightsWorld;
    std::vector<float> mLightPower;
    std::vector<gpu::GpuLight> mGpuLights;
    gl::DynamicBuffer mLightBuffer{"lights SSBO"};
    gl::Buffer mFrameUbo;
    Camera mCamera;
    std::unique_ptr<Renderer> mRenderer;
    RenderTargets mTargets;
    // --overlay error: the brute-force forward image of the same frame, rendered on demand.
    std::unique_ptr<Renderer> mReference;
    RenderTargets mRefTargets;
    PassTimers mRefTimers;
    PassTimers mTimers;
    std::vector<FrameRecord> mHistory;
    uint64_t mFrame = 0;
    double mTime = 0;
};

}  // namespace tl
