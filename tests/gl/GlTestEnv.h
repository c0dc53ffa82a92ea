// GlTestEnv: one headless GL context per test process (EGL, llvmpipe in CI), plus
// helpers to build small scenes and compare images.
#pragma once
#include <gtest/gtest.h>

#include <memory>

#include "GlContext.h"
#include "Lab.h"
#include "LightGenerator.h"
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
