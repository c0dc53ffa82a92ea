#include <gtest/gtest.h>

#include <cstring>

#include "LightGenerator.h"

namespace {

constexpr uint64_t GOLDEN_UNIFORM = 14941612612134280756ull, GOLDEN_CLUSTERS = 6930083798118452434ull;

tl::SceneData boxScene() {
    tl::SceneData s;
    s.bounds = tl::Aabb{glm::vec3(-18, 0, -8), glm::vec3(18, 14, 8)};
    s.floorY = 0.0f;
    return s;
}

uint64_t fnv1a(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

bool inside(const tl::Aabb& b, const glm::vec3& p) {
    return glm::all(glm::greaterThanEqual(p, b.min)) && glm::all(glm::lessThanEqual(p, b.max));
}

TEST(LightDistribution, ParseAndToString) {
    for (auto d : {tl::LightDistribution::Uniform, tl::LightDistribution::Floor, tl::LightDistribution::Clusters})
        EXPECT_EQ(tl::parseLightDistribution(tl::toString(d)), d);
    EXPECT_EQ(tl::parseLightDistribution("Clusters"), tl::LightDistribution::Clusters);
    EXPECT_FALSE(tl::parseLightDistribution("spiral").has_value());
}

TEST(LightGenerator, SameSeedSameBits) {
    tl::SceneData s = boxScene();
    for (auto d : {tl::LightDistribution::Uniform, tl::LightDistribution::Floor, tl::LightDistribution::Clusters}) {
        tl::LightParams p{4096, 1.0f, 3.0f, d, 7};
        auto a = tl::generateLights(s, p), b = tl::generateLights(s, p);
        ASSERT_EQ(a.size(), 4096u);
        EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(tl::Light)));
        p.seed = 8;
        auto c = tl::generateLights(s, p);
        EXPECT_NE(0, std::memcmp(a.data(), c.data(), a.size() * sizeof(tl::Light)));
        // A smaller count is a prefix of a larger one.
        p.seed = 7;
        p.count = 100;
        auto prefix = tl::generateLights(s, p);
        EXPECT_EQ(0, std::memcmp(a.data(), prefix.data(), prefix.size() * sizeof(tl::Light)));
    }
}

// Golden values: a change here changes every benchmark's light set; update deliberately.
TEST(LightGenerator, GoldenChecksum) {
    tl::SceneData s = boxScene();
    tl::LightParams p{64, 1.0f, 3.0f, tl::LightDistribution::Uniform, 1};
    auto lights = tl::generateLights(s, p);
    EXPECT_EQ(fnv1a(lights.data(), lights.size() * sizeof(tl::Light)), GOLDEN_UNIFORM);
    p.distribution = tl::LightDistribution::Clusters;
    lights = tl::generateLights(s, p);
    EXPECT_EQ(fnv1a(lights.data(), lights.size() * sizeof(tl::Light)), GOLDEN_CLUSTERS);
}

TEST(LightGenerator, DistributionsStayInBounds) {
    tl::SceneData s = boxScene();
    for (auto d : {tl::LightDistribution::Uniform, tl::LightDistribution::Floor, tl::LightDistribution::Clusters}) {
        auto lights = tl::generateLights(s, {20000, 0.5f, 2.0f, d, 3});
        for (const tl::Light& l : lights) {
            ASSERT_TRUE(inside(s.bounds, l.position)) << tl::toString(d);
            ASSERT_GE(l.radius, 0.5f);
            ASSERT_LE(l.radius, 2.0f);
            ASSERT_GE(l.intensity, 1.0f);
            ASSERT_LE(l.intensity, 2.0f);
            float mx = glm::max(l.color.r, glm::max(l.color.g, l.color.b));
            float mn = glm::min(l.color.r, glm::min(l.color.g, l.color.b));
            ASSERT_FLOAT_EQ(mx, 1.0f);
            ASSERT_LE(mn, 0.36f);  // saturated
            if (d == tl::LightDistribution::Floor) {
                ASSERT_GE(l.position.y, 0.3f);
                ASSERT_LE(l.position.y, 2.0f);
            }
        }
    }
}

TEST(LightGenerator, ClustersCrowd) {
    tl::SceneData s = boxScene();
    auto lights = tl::generateLights(s, {4000, 1.0f, 1.0f, tl::LightDistribution::Clusters, 5});
    // Count lights per 2x2 m xz cell: clusters put far more into the busiest cell than uniform.
    auto busiest = [&](const std::vector<tl::Light>& ls) {
        std::vector<int> cells(18 * 8, 0);
        int best = 0;
        for (const tl::Light& l : ls) {
            int cx = std::clamp(int((l.position.x + 18) / 2), 0, 17), cz = std::clamp(int((l.position.z + 8) / 2), 0, 7);
            best = std::max(best, ++cells[cz * 18 + cx]);
        }
        return best;
    };
    auto uniform = tl::generateLights(s, {4000, 1.0f, 1.0f, tl::LightDistribution::Uniform, 5});
    EXPECT_GT(busiest(lights), 3 * busiest(uniform));
}

TEST(LightGenerator, CountLimitsAndAnimation) {
    tl::SceneData s = boxScene();
    EXPECT_TRUE(tl::generateLights(s, {0, 1, 2, tl::LightDistribution::Uniform, 1}).empty());
    EXPECT_EQ(tl::generateLights(s, {2000000, 1, 2, tl::LightDistribution::Uniform, 1}).size(), tl::MAX_LIGHTS);
    auto lights = tl::generateLights(s, {256, 1, 2, tl::LightDistribution::Floor, 1});
    auto moved = lights;
    tl::animateLights(moved, 0.0);
    for (size_t i = 0; i < lights.size(); ++i) EXPECT_EQ(moved[i].position, lights[i].animCenter);
    tl::animateLights(moved, 3.5);
    auto again = lights;
    tl::animateLights(again, 3.5);
    bool anyMoved = false;
    for (size_t i = 0; i < lights.size(); ++i) {
        EXPECT_EQ(moved[i].position, again[i].position);
        float d = glm::length(moved[i].position - lights[i].animCenter);
        EXPECT_LE(d, 2.0f * lights[i].animRadius + lights[i].animBob + 1e-4f);
        anyMoved |= d > 1e-3f;
    }
    EXPECT_TRUE(anyMoved);
}

}  // namespace
