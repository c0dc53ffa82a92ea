// GlTestEnv: one headless GL context per test process (EGL, llvmpipe in CI), plus
// helpers to build small scenes, light them, render them in a Lab, compare images and
// build the CPU binner's lists for the same frame.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "Camera.h"
#include "CpuBinner.h"
#include "GlContext.h"
#include "Lab.h"
#include "LightGenerator.h"
#include "MeshBuilder.h"
#include "SceneData.h"
#include "ScreenBounds.h"
#include "TileGrid.h"

#if defined(__SANITIZE_ADDRESS__)
#define TL_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TL_TEST_ASAN 1
#endif
#endif
#ifdef TL_TEST_ASAN
#include <sanitizer/lsan_interface.h>
#endif

namespace tl::test {

#ifdef TL_TEST_ASAN
// Under ASan (TILELAB_SANITIZE) the leak check runs after the last test, while the shared
// context and with it Mesa's driver are alive. At exit Mesa (not instrumented) unloads its
// driver; what the driver's own globals still pointed at then looks leaked, with a stack in
// the unloaded library that LeakSanitizer can neither symbolize nor suppress. Checking here
// still catches every leak of ours, and turns the exit-time check off.
// (ASAN_OPTIONS=detect_leaks=0 makes this a no-op.)
class LeakCheckAfterLastTest : public ::testing::Environment {
public:
    void TearDown() override { __lsan_do_leak_check(); }
};
inline ::testing::Environment* const gLeakCheckAfterLastTest =
    ::testing::AddGlobalTestEnvironment(new LeakCheckAfterLastTest);
#endif

inline gl::HeadlessContext& glContext() {
    static std::unique_ptr<gl::HeadlessContext> ctx = [] {
        auto r = gl::HeadlessContext::create(false);
        if (!r) {
            ADD_FAILURE() << r.error();
            std::abort();
        }
        return std::move(r.value());
    }();
    return *ctx;
}

// A flat square floor (size x size, y = 0) with one material, looked at from above.
inline std::unique_ptr<SceneData> makePlaneScene(float size, glm::vec4 color, float specular, float shininess) {
    auto s = std::make_unique<SceneData>();
    s->name = "plane";
    float h = size * 0.5f;
    glm::vec3 n(0, 1, 0);
    s->vertices = {{{-h, 0, -h}, n, {0, 0}, {1, 0, 0, 1}}, {{h, 0, -h}, n, {1, 0}, {1, 0, 0, 1}},
                   {{h, 0, h}, n, {1, 1}, {1, 0, 0, 1}},   {{-h, 0, h}, n, {0, 1}, {1, 0, 0, 1}}};
    s->indices = {0, 2, 1, 0, 3, 2};
    Material m;
    m.baseColor = color;
    m.specular = specular;
    m.shininess = shininess;
    s->materials = {m};
    Primitive p;
    p.indexCount = 6;
    p.vertexCount = 4;
    p.localBounds.extend(glm::vec3(-h, 0, -h));
    p.localBounds.extend(glm::vec3(h, 0, h));
    s->primitives = {p};
    s->instances = {glm::mat4(1.0f)};
    s->batches = {DrawBatch{0, 0, 1}};
    s->bounds = p.localBounds;
    s->nearPlane = 0.1f;
    s->farPlane = 100.0f;
    s->bookmarks = {CameraBookmark{"bench", {0, 8, 0.01f}, 0, -89.0f, 60}};
    return s;
}

// A small enclosed room (floor, walls, a few pillars) with an alpha-blended banner:
// enough depth complexity and transparency to test renderers against forward, cheap
// enough for llvmpipe with MSAA. banners = 2: a second one (green) behind the first, overlapping
// it on screen from the bench camera (transparent fragments behind transparent fragments).
inline std::unique_ptr<SceneData> makeTestRoom(int banners = 1) {
    auto s = std::make_unique<SceneData>();
    s->name = "test-room";
    Material stone;
    stone.baseColor = glm::vec4(0.7f, 0.65f, 0.6f, 1.0f);
    stone.specular = 0.3f;
    Material banner;
    banner.baseColor = glm::vec4(0.8f, 0.1f, 0.1f, 0.6f);
    banner.alphaMode = AlphaMode::Blend;
    banner.doubleSided = true;
    Material banner2 = banner;
    banner2.baseColor = glm::vec4(0.1f, 0.7f, 0.2f, 0.5f);
    s->materials = {stone, banner, banner2};
    MeshBuilder mb(*s);
    mb.begin(0);
    mb.patch({-10, 0, 10}, {20, 0, 0}, {0, 0, -20}, 8, 8, 2.0f);     // floor, facing +y
    mb.patch({-10, 0, -10}, {20, 0, 0}, {0, 6, 0}, 8, 3, 2.0f);      // back wall, facing +z
    mb.patch({-10, 0, 10}, {0, 0, -20}, {0, 6, 0}, 8, 3, 2.0f);      // left wall... facing +x
    mb.patch({10, 0, -10}, {0, 0, 20}, {0, 6, 0}, 8, 3, 2.0f);       // right wall, facing -x
    for (int i = 0; i < 4; ++i) mb.box({-7.0f + 4.5f * i, 0, -3}, {-6.2f + 4.5f * i, 5, -2.2f}, 2.0f, 1.0f);
    uint32_t room = mb.end();
    mb.begin(1);
    mb.patch({-3, 1, 2}, {6, 0, 0}, {0, 3.5f, 0}, 4, 4, 1.0f);       // banner, facing +z
    uint32_t ban = mb.end();
    glm::mat4 id(1.0f);
    addBatch(*s, room, std::span<const glm::mat4>(&id, 1));
    addBatch(*s, ban, std::span<const glm::mat4>(&id, 1));
    if (banners > 1) {
        mb.begin(2);
        mb.patch({-1, 0.5f, 0}, {6, 0, 0}, {0, 3.0f, 0}, 4, 4, 1.0f);   // behind the first, shifted right
        uint32_t ban2 = mb.end();
        addBatch(*s, ban2, std::span<const glm::mat4>(&id, 1));
    }
    computeSceneBounds(*s);
    s->floorY = 0;
    s->nearPlane = 0.1f;
    s->farPlane = 100.0f;
    s->suggestedLightRadius = 2.5f;
    s->bookmarks = {lookAtBookmark("bench", {0, 1.7f, 9}, {0, 1.5f, -5})};
    return s;
}

inline Light makeLight(glm::vec3 p, float r, glm::vec3 c, float intensity) {
    Light l;
    l.position = l.animCenter = p;
    l.radius = r;
    l.color = c;
    l.intensity = intensity;
    return l;
}

// `count` lights generated for the test room: radii rMin..rMax, distribution d, from `seed`.
inline std::vector<Light> roomLights(uint32_t count, uint32_t seed, float rMin, float rMax,
                                     LightDistribution d = LightDistribution::Uniform) {
    auto scene = makeTestRoom();
    LightParams p;
    p.count = count;
    p.radiusMin = rMin;
    p.radiusMax = rMax;
    p.distribution = d;
    p.seed = seed;
    return generateLights(*scene, p);
}

// Cameras for the test room: its bench bookmark, then n random ones inside the room (some
// lights then hold the camera or cross the near plane).
inline std::vector<Camera> roomCameras(uint32_t seed, int n) {
    std::vector<Camera> out;
    Camera bench;
    bench.setBookmark(makeTestRoom()->bookmarks[0]);
    out.push_back(bench);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> x(-8.5f, 8.5f), y(0.5f, 5.0f), yaw(-180.0f, 180.0f), pitch(-35.0f, 35.0f);
    for (int i = 0; i < n; ++i) {
        Camera c = bench;
        c.position = {x(rng), y(rng), x(rng)};
        c.yawDeg = yaw(rng);
        c.pitchDeg = pitch(rng);
        out.push_back(c);
    }
    return out;
}

// The settings the tiler tests start from: 160 x 96, tiles of 16, depth 4096 (nothing drops
// unless a test lowers it), transparency on, one light.
inline Settings tilerSettings(const std::string& renderer) {
    Settings s;
    s.scene = "atrium";
    s.renderer = renderer;
    s.width = 160;
    s.height = 96;
    s.lights = 1;
    s.tileSize = 16;
    s.tileDepth = 4096;
    s.transparency = true;
    return s;
}

// A Lab showing settings `s`, the GL context made first. With `room`, the test room replaces
// s.scene (s.scene stays the label); its lights come from set() or lab.useLights().
struct TestLab {
    bool context = (glContext(), true);   // before Lab's constructor makes GL objects
    Lab lab;
    explicit TestLab(const Settings& s, bool room = false) {
        EXPECT_EQ(lab.apply(s), "");
        if (room) lab.useScene(makeTestRoom());
    }
    // The test room lit by `lights`.
    TestLab(const Settings& s, std::vector<Light> lights) : TestLab(s, true) { lab.useLights(std::move(lights)); }
    // New settings, lights and (unless null) camera position and angles.
    void set(const Settings& s, std::vector<Light> lights, const Camera* cam) {
        EXPECT_EQ(lab.apply(s), "");
        lab.useLights(std::move(lights));
        if (cam) {
            lab.camera().position = cam->position;
            lab.camera().yawDeg = cam->yawDeg;
            lab.camera().pitchDeg = cam->pitchDeg;
        }
    }
    // Renders `frames` frames, dt seconds apart, and reads the image back (RGBA8, top row first).
    std::vector<uint8_t> renderImage(int frames = 1, double dt = 0) {
        for (int i = 0; i < frames; ++i) lab.frame(dt);
        return lab.targets().readLdr();
    }
    // Renders one frame and returns the renderer's tile lists (empty, and a failure, if it has none).
    binning::TileLists renderLists() {
        lab.frame(0);
        const binning::TileLists* l = lab.renderer().tileLists();
        EXPECT_NE(l, nullptr);
        return l ? *l : binning::TileLists{};
    }
};

// Two builds of the same lists (TileLists or ClusterLists) are identical: visible lights,
// offsets, counts, dropped counts and every index, in order.
template <class Lists>
void expectIdenticalLists(const Lists& a, const Lists& b, const std::string& what) {
    EXPECT_EQ(a.visibleLights, b.visibleLights) << what;
    EXPECT_EQ(a.offset, b.offset) << what;
    EXPECT_EQ(a.count, b.count) << what;
    EXPECT_EQ(a.dropped, b.dropped) << what;
    EXPECT_TRUE(a.indices == b.indices) << what;
}

// The CPU binner's lists (fast variant, refineRows off: the GPU tilers test whole rects) for
// the lab's current lights and camera under settings s.
inline binning::TileLists cpuLists(Lab& lab, const Settings& s, std::span<const glm::vec2> tileDepth = {}) {
    binning::BinningOptions o;
    o.bounds = binning::parseBoundsMethod(s.bounds).value();
    o.overflow = binning::parseOverflowPolicy(s.overflow).value();
    o.tileDepth = uint32_t(s.tileDepth);
    o.refineRows = false;
    o.variant = binning::CpuTilerVariant::Fast;
    binning::CpuBinner b;
    b.setOptions(o);
    binning::TileLists out;
    b.bin(lab.lightsWorld(), lab.viewMatrix(), lab.projMatrix(),
          binning::TileGrid::make(uint32_t(s.width), uint32_t(s.height), uint32_t(s.tileSize)), out, tileDepth, lab.lightPower());
    return out;
}

// True when light `id`'s pixel rect (or its frustum cull) is within a hair of deciding
// differently for a tile: an edge within 0.02 pixels of a tile boundary. The CPU and GPU
// rect maths (float, two processors) may then disagree.
inline bool nearTileEdge(Lab& lab, const Settings& s, uint32_t id) {
    const glm::vec4 L = lab.lightsWorld()[id];
    auto v = binning::ViewSetup::make(lab.viewMatrix(), lab.projMatrix(), glm::vec2(s.width, s.height));
    const glm::vec4 r = binning::screenBounds(binning::parseBoundsMethod(s.bounds).value(), L, v);
    const float S = float(s.tileSize), eps = 0.02f;
    auto near = [&](float x) { return std::abs(x - std::round(x / S) * S) < eps || std::abs(x - float(s.width)) < eps ||
                                      std::abs(x - float(s.height)) < eps; };
    if (!binning::sphereInFrustum(L, v)) return true;   // cull boundary: the rect is empty anyway
    return near(r.x) || near(r.y) || near(r.z) || near(r.w);
}

struct ImageDiff {
    int differing = 0;   // pixels with any channel differing by more than tolerance
    int maxDiff = 0;
};

// Mean absolute difference per colour channel (0..255) of two RGBA8 images of one size.
inline double meanAbsDiff(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    double e = 0;
    for (size_t i = 0; i + 3 < a.size(); i += 4)
        for (int c = 0; c < 3; ++c) e += std::abs(int(a[i + c]) - int(b[i + c]));
    return e / double(a.size() / 4 * 3);
}

inline ImageDiff diffImages(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int tolerance) {
    ImageDiff d;
    for (size_t i = 0; i + 3 < a.size(); i += 4) {
        int m = 0;
        for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(a[i + c]) - int(b[i + c])));
        d.maxDiff = std::max(d.maxDiff, m);
        if (m > tolerance) ++d.differing;
    }
    return d;
}

}  // namespace tl::test
