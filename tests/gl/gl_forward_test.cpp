// The forward renderer against the shading formula evaluated on the CPU: one light over
// a plane, checked at sampled pixels (after tone mapping and sRGB encoding).
#include <gtest/gtest.h>

#include <cmath>

#include "GlTestEnv.h"

using namespace tl;

namespace {
float atten(float d, float r) { float x = d / r; float a = std::max(1.0f - x * x, 0.0f); return a * a; }
float aces(float x) { return std::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f); }
float srgb(float c) { return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f; }
}  // namespace

TEST(ForwardRenderer, SingleLightOverPlaneMatchesCpuFormula) {
    test::glContext();
    Settings s;
    s.renderer = "forward";
    s.width = 96;
    s.height = 64;
    s.lights = 1;
    s.ambient = 0.05f;
    s.exposure = 1.0f;
    Lab lab;
    ASSERT_EQ(lab.apply(s), "");
    const glm::vec4 albedo(0.8f, 0.6f, 0.4f, 1.0f);
    const float spec = 0.5f, shin = 16.0f;
    lab.useScene(test::makePlaneScene(40, albedo, spec, shin));
    Light L = test::makeLight({1.0f, 1.5f, -0.5f}, 4.0f, {1.0f, 0.9f, 0.7f}, 2.0f);
    lab.useLights({L});
    lab.frame(0);
    auto img = lab.targets().readLdr();
    ASSERT_EQ(img.size(), size_t(96 * 64 * 4));

    glm::mat4 inv = glm::inverse(lab.projMatrix() * lab.viewMatrix());
    glm::vec3 eye = lab.camera().position;
    int checked = 0, lit = 0;
    for (int py = 2; py < 64; py += 5) {
        for (int px = 2; px < 96; px += 5) {
            // Pixel centre ray -> plane y = 0. (readLdr is top row first.)
            float nx = (px + 0.5f) / 96 * 2 - 1, ny = 1 - (py + 0.5f) / 64 * 2;
            glm::vec4 a = inv * glm::vec4(nx, ny, -1, 1), b = inv * glm::vec4(nx, ny, 1, 1);
            glm::vec3 p0 = glm::vec3(a) / a.w, p1 = glm::vec3(b) / b.w;
            float t = p0.y / (p0.y - p1.y);
            glm::vec3 P = p0 + (p1 - p0) * t;
            if (std::abs(P.x) > 19 || std::abs(P.z) > 19) continue;
            glm::vec3 N(0, 1, 0), V = glm::normalize(eye - P);
            glm::vec3 c = glm::vec3(s.ambient) * glm::vec3(albedo);
            glm::vec3 toL = L.position - P;
            float d = glm::length(toL);
            if (d < L.radius) {
                glm::vec3 l = toL / d;
                float ndl = std::max(glm::dot(N, l), 0.0f);
                if (ndl > 0) {
                    glm::vec3 h = glm::normalize(l + V);
                    float sp = spec * std::pow(std::max(glm::dot(N, h), 0.0f), shin);
                    c += L.color * (L.intensity * atten(d, L.radius)) * (glm::vec3(albedo) * ndl + glm::vec3(sp));
                    ++lit;
                }
            }
            for (int ch = 0; ch < 3; ++ch) {
                float expect = srgb(aces(c[ch] * s.exposure)) * 255.0f;
                int got = img[(size_t(py) * 96 + px) * 4 + ch];
                EXPECT_NEAR(got, expect, 2.0) << "pixel " << px << "," << py << " channel " << ch;
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 150);
    EXPECT_GT(lit, 20) << "the light must reach a good part of the sampled pixels";
}

TEST(ForwardRenderer, NoLightsGivesAmbientOnly) {
    test::glContext();
    Settings s;
    s.renderer = "forward";
    s.width = 32;
    s.height = 32;
    s.lights = 0;
    Lab lab;
    ASSERT_EQ(lab.apply(s), "");
    lab.useScene(test::makePlaneScene(40, glm::vec4(1), 0, 8));
    lab.useLights({});
    lab.frame(0);
    auto img = lab.targets().readLdr();
    int expect = int(std::lround(srgb(aces(s.ambient)) * 255.0f));
    EXPECT_NEAR(img[(16 * 32 + 16) * 4], expect, 1);
}
