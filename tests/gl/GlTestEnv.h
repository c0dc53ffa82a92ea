// GlTestEnv: one headless GL context per test process (EGL, llvmpipe in CI), plus
// helpers to build small scenes and compare images.
#pragma once
#include <gtest/gtest.h>

#include <memory>

#include "GlContext.h"
#include "Lab.h"
#include "LightGenerator.h"
#include "MeshBuilder.h"
#include "SceneData.h"

namespace tl::test {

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
// enough for llvmpipe with MSAA.
inline std::unique_ptr<SceneData> makeTestRoom() {
    auto s = std::make_unique<SceneData>();
    s->name = "test-room";
    Material stone;
    stone.baseColor = glm::vec4(0.7f, 0.65f, 0.6f, 1.0f);
    stone.specular = 0.3f;
    Material banner;
    banner.baseColor = glm::vec4(0.8f, 0.1f, 0.1f, 0.6f);
    banner.alphaMode = AlphaMode::Blend;
    banner.doubleSided = true;
    s->materials = {stone, banner};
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

struct ImageDiff {
    int differing = 0;   // pixels with any channel differing by more than tolerance
    int maxDiff = 0;
};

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
