#include "Lab.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <epoxy/gl.h>

#include "GltfLoader.h"
#include "ShaderLoader.h"
#include "ProceduralScenes.h"
#include "CpuBinner.h"
#include "gpu_shared.h"

namespace tl {

using Clock = std::chrono::steady_clock;

Lab::Lab() {
    mFrameUbo = gl::makeBuffer("frame UBO", sizeof(gpu::GpuFrame), nullptr, 0);
}

Lab::~Lab() = default;

static bool isBuiltin(const std::string& name) {
    for (const std::string& b : builtinSceneNames()) if (b == name) return true;
    return name == "grass";
}

std::string Lab::loadScene(const Settings& s) {
    Result<SceneData> r = isBuiltin(s.scene) ? makeBuiltinScene(s.scene) : loadGltf(s.scene, GltfLoadOptions{s.fitTo});
    if (!r) return r.error();
    auto scene = std::make_unique<SceneData>(std::move(r.value()));
    auto gpuScene = std::make_unique<GpuScene>(*scene);
    mScene = std::move(scene);
    mGpuScene = std::move(gpuScene);
    return "";
}

std::string checkGpuLimits(const Settings& s) {
    GLint color = 0, depth = 0, samples = 0, size = 0;
    glGetIntegerv(GL_MAX_COLOR_TEXTURE_SAMPLES, &color);
    glGetIntegerv(GL_MAX_DEPTH_TEXTURE_SAMPLES, &depth);
    glGetIntegerv(GL_MAX_SAMPLES, &samples);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &size);
    const int maxMsaa = std::min({color, depth, samples});
    if (s.msaa > 1 && maxMsaa > 0 && s.msaa > maxMsaa)
        return "msaa: " + std::to_string(s.msaa) + " samples, but this GL implementation supports at most " +
               std::to_string(maxMsaa) + " (GL_MAX_COLOR_TEXTURE_SAMPLES " + std::to_string(color) +
               ", GL_MAX_DEPTH_TEXTURE_SAMPLES " + std::to_string(depth) + ", GL_MAX_SAMPLES " + std::to_string(samples) + ")";
    if (size > 0 && (s.width > size || s.height > size))
        return "width x height: " + std::to_string(s.width) + "x" + std::to_string(s.height) +
               " is over this GL implementation's largest texture (GL_MAX_TEXTURE_SIZE " + std::to_string(size) + ")";
    return "";
}

std::string Lab::apply(const Settings& in) {
    // Out-of-range values and structures over the memory budget are refused as a whole:
    // the window keeps running with the previous settings.
    if (std::string e = validate(in); !e.empty()) return e;
    if (std::string e = checkGpuLimits(in); !e.empty()) return e;
    Settings s = in;
    std::string err;
    const Settings old = mSettings;
    bool sceneChanged = mFirst || s.scene != old.scene || s.fitTo != old.fitTo;
    if (sceneChanged) {
        if (std::string e = loadScene(s); !e.empty()) {
            err = e;
            s.scene = old.scene;   // keep the current scene
            s.fitTo = old.fitTo;
            sceneChanged = false;
            if (!mScene) return err;
        }
    }
    if (sceneChanged || s.camera != old.camera) {
        const CameraBookmark* b = mScene->bookmark(s.camera);
        if (!b) {
            if (err.empty()) err = "scene '" + mScene->name + "' has no camera bookmark '" + s.camera + "'";
            s.camera = sceneChanged ? "bench" : old.camera;
            b = mScene->bookmark("bench");
        }
        if (b) mCamera.setBookmark(*b);
        mCamera.nearPlane = mScene->nearPlane;
        mCamera.farPlane = mScene->farPlane;
    }
    if (mFirst || s.renderer != old.renderer || s.compareTilers != old.compareTilers) {
        std::string e;
        auto r = makeRenderer(s.renderer, s.compareTilers, e);
        if (!r) {
            if (err.empty()) err = e;
            s.renderer = old.renderer;
        } else {
            mRenderer = std::move(r);
        }
    }
    bool lightsChanged = mFirst || sceneChanged || s.lights != old.lights || s.lightRadius != old.lightRadius ||
                         s.lightRadiusSpread != old.lightRadiusSpread || s.lightDistribution != old.lightDistribution ||
                         s.seed != old.seed || s.lightIntensity != old.lightIntensity;
    mSettings = s;
    mFirst = false;
    if (lightsChanged) regenerateLights();
    return err;
}

void Lab::regenerateLights() {
    LightParams p;
    p.count = uint32_t(mSettings.lights);
    float r = mSettings.lightRadius > 0 ? mSettings.lightRadius : mScene->suggestedLightRadius;
    p.radiusMin = r * (1.0f - mSettings.lightRadiusSpread);
    p.radiusMax = r * (1.0f + mSettings.lightRadiusSpread);
    p.distribution = parseLightDistribution(mSettings.lightDistribution).value_or(LightDistribution::Uniform);
    p.seed = uint32_t(mSettings.seed);
    mLights = generateLights(*mScene, p);
    mTime = 0;
    uploadLights();
}

void Lab::uploadLights() {
    mLightsWorld.resize(mLights.size());
    mGpuLights.resize(mLights.size());
    mLightPower.resize(mLights.size());
    for (size_t i = 0; i < mLights.size(); ++i) {
        const Light& l = mLights[i];
        mLightsWorld[i] = glm::vec4(l.position, l.radius);
        mGpuLights[i].posRadius = mLightsWorld[i];
        mGpuLights[i].colorIntensity = glm::vec4(l.color, l.intensity * mSettings.lightIntensity);
        mLightPower[i] = gpu::tl_lightPower(mGpuLights[i].colorIntensity);
    }
    mLightBuffer.upload(mGpuLights.data(), mGpuLights.size() * sizeof(gpu::GpuLight));
}

void Lab::useScene(std::unique_ptr<SceneData> scene) {
    mGpuScene = std::make_unique<GpuScene>(*scene);
    mScene = std::move(scene);
    if (const CameraBookmark* b = mScene->bookmark(mSettings.camera)) mCamera.setBookmark(*b);
    mCamera.nearPlane = mScene->nearPlane;
    mCamera.farPlane = mScene->farPlane;
}

void Lab::saveBookmark(const std::string& name) {
    CameraBookmark b = mCamera.bookmark(name);
    for (CameraBookmark& e : mScene->bookmarks)
        if (e.name == name) { e = b; return; }
    mScene->bookmarks.push_back(b);
}

void Lab::useLights(std::vector<Light> lights) {
    mLights = std::move(lights);
    uploadLights();
}

glm::mat4 Lab::viewMatrix() const { return mCamera.view(); }
glm::mat4 Lab::projMatrix() const {
    return mCamera.proj(float(mSettings.width) / float(std::max(mSettings.height, 1)));
}

FrameStats* Lab::statsOf(uint64_t frame) {
    if (mHistory.empty()) return nullptr;
    uint64_t first = mHistory.front().stats.frame;
    if (frame < first || frame - first >= mHistory.size()) return nullptr;
    return &mHistory[frame - first].stats;
}

void Lab::collectTimers() {
    auto into = [&](gl::GpuTimer& t, double FrameStats::*m) {
        t.collect([&](uint64_t f, double ms) { if (FrameStats* s = statsOf(f)) s->*m = ms; });
    };
    into(mTimers.frame, &FrameStats::gpuFrameMs);
    into(mTimers.depth, &FrameStats::depthPrepassMs);
    into(mTimers.tiling, &FrameStats::gpuTilingMs);
    into(mTimers.tilingFine, &FrameStats::gpuTilingFineMs);
    into(mTimers.shading, &FrameStats::shadingMs);
}

void Lab::frame(double dt) {
    auto t0 = Clock::now();
    gl::DebugGroup g("frame");
    double lightsWaitMs = 0;   // the lights' staging wait, added to the tile lists' below
    if (mSettings.animate) {
        mTime += dt * mSettings.animationSpeed;
        animateLights(mLights, mTime);
        uploadLights();
        lightsWaitMs = mLightBuffer.waitMs();
    }
    mTargets.ensure(mSettings.width, mSettings.height, mSettings.msaa);
    glm::mat4 view = viewMatrix(), proj = projMatrix();
    gpu::GpuFrame f{};
    f.view = view;
    f.proj = proj;
    f.viewProj = proj * view;
    f.cameraPos = glm::vec4(mCamera.position, 1.0f);
    f.ambient = glm::vec4(glm::vec3(mSettings.ambient), mSettings.exposure);
    // The tile grid the frame's lists use: a renderer may fix its own tile size and use
    // unbounded lists (tiled-deferred's candidates; no cap: counts.y = ~0, the count overlay's
    // "at the cap").
    const RendererTiling tiling = rendererTiling(mSettings.renderer);
    const int S = tiling.fixedTileSize ? int(tiling.fixedTileSize) : mSettings.tileSize;
    const bool unboundedLists = tiling.unbounded || mSettings.overflow == "unbounded";
    f.viewport = glm::uvec4(mSettings.width, mSettings.height, S, (mSettings.width + S - 1) / S);
    f.counts = glm::uvec4(uint32_t(mLights.size()), unboundedLists ? 0xffffffffu : uint32_t(mSettings.tileDepth),
                          (mSettings.height + S - 1) / S, 0);
    f.clip = glm::vec4(mCamera.nearPlane, mCamera.farPlane, 0, 0);
    glNamedBufferSubData(mFrameUbo.id(), 0, sizeof f, &f);

    FrameRecord rec{mSettings, FrameStats{}};
    rec.stats.frame = mFrame;
    mHistory.push_back(rec);
    FrameStats& stats = mHistory.back().stats;
    FrameContext ctx{mSettings, *mGpuScene, mTargets, view, proj, mCamera.position, mFrameUbo.id(),
                     mLightBuffer.id(), uint32_t(mLights.size()), mLightsWorld, mFrame, stats, mTimers, mLightPower};
    mTimers.frame.begin(mFrame);
    mRenderer->render(ctx);
    if (lightsWaitMs > 0) stats.uploadWaitMs = (std::isnan(stats.uploadWaitMs) ? 0.0 : stats.uploadWaitMs) + lightsWaitMs;
    mTargets.resolveAndTonemap(mSettings.exposure);
    if (mSettings.overlay == "waste" && mRenderer->tileHeaderBuffer() && mRenderer->tileIndexBuffer()) {
        const uint32_t S = f.viewport.z;
        auto [wasted, listed] = mTargets.computeWaste(mRenderer->tileHeaderBuffer(), mRenderer->tileIndexBuffer(), mLightBuffer.id(),
                                                      mFrameUbo.id(), glm::inverse(proj * view), (uint32_t(mSettings.width) + S - 1) / S,
                                                      (uint32_t(mSettings.height) + S - 1) / S);
        stats.wasteShare = listed ? double(wasted) / double(listed) : 0.0;
        mTargets.drawOverlay("waste", mTargets.wasteBuffer(), mFrameUbo.id(), mSettings.overlayOpacity, 1.0f, mSettings.tileGrid);
    }
    if ((mSettings.overlay == "count" || mSettings.overlay == "saturation") && mRenderer->tileHeaderBuffer()) {
        float scale = float(mSettings.tileDepth);
        // Unbounded lists: the colour scale is the fullest tile's count (from the delayed stats).
        if (unboundedLists) scale = std::isfinite(stats.maxTileLights) && stats.maxTileLights > 0 ? float(stats.maxTileLights) : 64.0f;
        if (mSettings.overlay == "saturation") scale = 64.0f;
        mTargets.drawOverlay(mSettings.overlay, mRenderer->tileHeaderBuffer(), mFrameUbo.id(), mSettings.overlayOpacity, scale,
                             mSettings.tileGrid);
    }
    mTimers.frame.end();
    if (mSettings.overlay == "error") errorOverlay(stats, view, proj);
    stats.cpuFrameMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    ++mFrame;
    collectTimers();
}

// The error overlay: renders the forward image of this very frame (same lights, camera,
// targets size), compares the final images on the CPU and paints the differences,
// amplified 8x on a yellow-to-red ramp, over a darkened copy of the image.
void Lab::errorOverlay(FrameStats& stats, const glm::mat4& view, const glm::mat4& proj) {
    auto t0 = Clock::now();
    gl::DebugGroup g("overlay: error against forward");
    if (!mReference) {
        std::string e;
        mReference = makeRenderer("forward", e);
    }
    mRefTargets.ensure(mSettings.width, mSettings.height, mSettings.msaa);
    FrameStats refStats;
    FrameContext rctx{mSettings, *mGpuScene, mRefTargets, view, proj, mCamera.position, mFrameUbo.id(),
                      mLightBuffer.id(), uint32_t(mLights.size()), mLightsWorld, mFrame, refStats, mRefTimers, mLightPower};
    mReference->render(rctx);
    mRefTargets.resolveAndTonemap(mSettings.exposure);
    std::vector<uint8_t> img = mTargets.readLdr(), ref = mRefTargets.readLdr();
    int wrong = 0, worst = 0;
    float op = mSettings.overlayOpacity;
    for (size_t i = 0; i + 3 < img.size(); i += 4) {
        int d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(img[i + c]) - int(ref[i + c])));
        worst = std::max(worst, d);
        float gray = (0.3f * img[i] + 0.59f * img[i + 1] + 0.11f * img[i + 2]) * 0.5f;
        float o[3] = {gray, gray, gray};
        if (d > 1) {
            ++wrong;
            float t = std::min(1.0f, float(d) * 8.0f / 255.0f);
            o[0] = 255.0f;
            o[1] = 230.0f * (1.0f - t);
            o[2] = 0.0f;
        }
        for (int c = 0; c < 3; ++c) img[i + c] = uint8_t(std::clamp(img[i + c] * (1 - op) + o[c] * op, 0.0f, 255.0f));
    }
    // Back into the final image (GL rows are bottom first).
    size_t row = size_t(mSettings.width) * 4;
    std::vector<uint8_t> flipped(img.size());
    for (int y = 0; y < mSettings.height; ++y) std::memcpy(&flipped[y * row], &img[(mSettings.height - 1 - y) * row], row);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(mTargets.ldrColor(), 0, 0, 0, mSettings.width, mSettings.height, GL_RGBA, GL_UNSIGNED_BYTE, flipped.data());
    stats.errorPixels = wrong;
    stats.errorMax = worst;
    stats.errorMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void Lab::finishTimings() {
    glFinish();
    collectTimers();
}

std::string Lab::shaderErrors() const {
    const std::string all = mRenderer->shaderErrors() + mTargets.tonemapProgram().lastError();
    if (all.empty()) return all;
    // One line per problem (programs share files: a missing scene.vert fails a dozen of them),
    // and a shader folder that is not there said once.
    std::string out;
    std::error_code ec;
    if (const auto root = gl::shaderRoot(); !std::filesystem::is_directory(root, ec))
        out = "the shader folder '" + root.string() + "' is not a folder that exists (set TILELAB_SHADER_DIR, or run from the build)\n";
    std::vector<std::string> seen;
    size_t at = 0;
    while (at < all.size()) {
        size_t nl = all.find('\n', at);
        if (nl == std::string::npos) nl = all.size();
        std::string line = all.substr(at, nl - at);
        at = nl + 1;
        if (line.empty() || std::find(seen.begin(), seen.end(), line) != seen.end()) continue;
        seen.push_back(line);
        out += line + "\n";
    }
    return out;
}

std::string Lab::reloadShaders(bool force) {
    mRenderer->reloadShaders(force);
    mTargets.reloadShaders();
    return shaderErrors();
}

TileDumpInfo Lab::dumpInfo() const {
    TileDumpInfo info;
    info.renderer = mSettings.renderer;
    info.bounds = mSettings.bounds;
    info.overflow = mSettings.overflow;
    glm::mat4 v = viewMatrix(), p = projMatrix();
    std::memcpy(info.view, &v[0][0], 64);
    std::memcpy(info.proj, &p[0][0], 64);
    info.lights.reserve(mLightsWorld.size() * 4);
    for (const glm::vec4& l : mLightsWorld) for (int k = 0; k < 4; ++k) info.lights.push_back(l[k]);
    return info;
}

std::string Lab::writeTileDump(const std::string& path) const {
    const binning::TileLists* lists = mRenderer ? const_cast<Renderer&>(*mRenderer).tileLists() : nullptr;
    if (!lists) return "--dump-tiles: renderer '" + mSettings.renderer + "' builds no tile lists";
    TileDumpInfo info = dumpInfo();
    info.depthBounds = mRenderer->tileDepthBounds();
    return tl::writeTileDump(path, info, *lists);
}

std::string Lab::writeClusterDump(const std::string& path) const {
    const binning::ClusterLists* lists = mRenderer ? mRenderer->clusterLists() : nullptr;
    if (!lists) return "--dump-clusters: renderer '" + mSettings.renderer + "' builds no cluster lists (use --renderer clustered)";
    return tl::writeClusterDump(path, dumpInfo(), *lists);
}

}  // namespace tl
