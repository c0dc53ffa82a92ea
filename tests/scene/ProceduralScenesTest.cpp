#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ProceduralScenes.h"

namespace {

void expectConsistent(const tl::SceneData& s) {
    ASSERT_FALSE(s.primitives.empty());
    for (const tl::Primitive& p : s.primitives) {
        ASSERT_LE(uint64_t(p.firstIndex) + p.indexCount, s.indices.size());
        ASSERT_LE(uint64_t(p.baseVertex) + p.vertexCount, s.vertices.size());
        ASSERT_EQ(p.indexCount % 3, 0u);
        ASSERT_GE(p.material, 0);
        ASSERT_LT(size_t(p.material), s.materials.size());
        for (uint32_t k = 0; k < p.indexCount; ++k) ASSERT_LT(s.indices[p.firstIndex + k], p.vertexCount);
    }
    for (const tl::DrawBatch& b : s.batches) {
        ASSERT_LT(b.primitive, s.primitives.size());
        ASSERT_LE(uint64_t(b.firstInstance) + b.instanceCount, s.instances.size());
    }
    for (const tl::Material& m : s.materials) {
        EXPECT_LT(m.baseColorTexture, int(s.images.size()));
        EXPECT_LT(m.normalTexture, int(s.images.size()));
        if (m.normalTexture >= 0) {
            EXPECT_FALSE(s.images[m.normalTexture].srgb);
        }
    }
    for (const tl::Image& img : s.images) {
        EXPECT_EQ(img.rgba8.size(), size_t(img.width) * img.height * 4);
        EXPECT_LE(img.width, 256);
    }
    for (const tl::Vertex& v : s.vertices) {
        ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-3f);
        ASSERT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-3f);
        ASSERT_NEAR(glm::dot(v.normal, glm::vec3(v.tangent)), 0.0f, 1e-3f);
        ASSERT_TRUE(v.tangent.w == 1.0f || v.tangent.w == -1.0f);
        ASSERT_TRUE(std::isfinite(v.uv.x) && std::isfinite(v.uv.y));
    }
    // Winding agrees with the vertex normals (front faces counter-clockwise).
    size_t wrong = 0, total = 0;
    for (const tl::Primitive& p : s.primitives)
        for (uint32_t t = 0; t < p.indexCount; t += 3) {
            const tl::Vertex* v[3];
            for (int k = 0; k < 3; ++k) v[k] = &s.vertices[p.baseVertex + s.indices[p.firstIndex + t + k]];
            glm::vec3 n = glm::cross(v[1]->position - v[0]->position, v[2]->position - v[0]->position);
            if (glm::length(n) < 1e-6f) continue;
            ++total;
            wrong += glm::dot(n, v[0]->normal + v[1]->normal + v[2]->normal) < 0.0f;
        }
    EXPECT_EQ(wrong, 0u) << "of " << total << " triangles in " << s.name;
    ASSERT_TRUE(s.bounds.valid());
    ASSERT_NE(s.bookmark("bench"), nullptr);
    ASSERT_NE(s.bookmark("overview"), nullptr);
    EXPECT_LT(s.nearPlane, s.farPlane);
}

bool inside(const tl::Aabb& b, const glm::vec3& p) {
    return glm::all(glm::greaterThanEqual(p, b.min)) && glm::all(glm::lessThanEqual(p, b.max));
}

TEST(Atrium, CountsBoundsBookmarks) {
    tl::SceneData s = tl::makeAtrium();
    expectConsistent(s);
    EXPECT_GE(s.drawnTriangles(), 100000u);
    glm::vec3 size = s.bounds.size();
    EXPECT_NEAR(size.x, 37.0f, 1.5f);
    EXPECT_NEAR(size.z, 17.0f, 1.5f);
    EXPECT_NEAR(size.y, 14.0f, 0.5f);
    EXPECT_NEAR(s.bounds.min.y, 0.0f, 1e-4f);
    EXPECT_EQ(s.floorY, 0.0f);
    EXPECT_FLOAT_EQ(s.suggestedLightRadius, 2.4f);
    const tl::CameraBookmark* bench = s.bookmark("bench");
    EXPECT_NEAR(bench->position.y, 1.7f, 0.05f);
    EXPECT_NEAR(bench->yawDeg, 90.0f, 5.0f);  // looking down the length (+X)
    EXPECT_TRUE(inside(s.bounds, bench->position));
    ASSERT_NE(s.bookmark("gallery"), nullptr);
    EXPECT_GT(s.bookmark("overview")->position.y, 14.0f);
    int blend = 0;
    for (const tl::Material& m : s.materials)
        if (m.alphaMode == tl::AlphaMode::Blend) {
            ++blend;
            EXPECT_TRUE(m.doubleSided);
            EXPECT_NEAR(m.baseColor.a, 0.6f, 0.05f);
        }
    EXPECT_GE(blend, 3);
}

TEST(Landscape, CountsAndDeterminism) {
    tl::SceneData s = tl::makeLandscape(1);
    expectConsistent(s);
    EXPECT_GE(s.instanceCount(), 5000u);
    EXPECT_GE(s.drawnTriangles(), 500000u);
    EXPECT_GE(s.batches.size(), 4u);
    glm::vec3 size = s.bounds.size();
    EXPECT_NEAR(size.x, 400.0f, 5.0f);
    EXPECT_NEAR(size.z, 400.0f, 5.0f);
    EXPECT_GT(s.floorY, s.bounds.min.y);
    EXPECT_LT(s.floorY, s.bounds.max.y);
    EXPECT_FLOAT_EQ(s.suggestedLightRadius, 6.0f);
    const tl::CameraBookmark* bench = s.bookmark("bench");
    EXPECT_TRUE(inside(s.bounds, bench->position));

    tl::SceneData again = tl::makeLandscape(1);
    ASSERT_EQ(again.instances.size(), s.instances.size());
    EXPECT_EQ(0, std::memcmp(again.instances.data(), s.instances.data(), s.instances.size() * sizeof(glm::mat4)));
    ASSERT_EQ(again.vertices.size(), s.vertices.size());
    EXPECT_EQ(0, std::memcmp(again.vertices.data(), s.vertices.data(), s.vertices.size() * sizeof(tl::Vertex)));
    tl::SceneData other = tl::makeLandscape(2);
    EXPECT_NE(0, std::memcmp(other.instances.data(), s.instances.data(), s.instances.size() * sizeof(glm::mat4)));
}

TEST(BuiltinScenes, NamesAndAliases) {
    auto names = tl::builtinSceneNames();
    EXPECT_NE(std::find(names.begin(), names.end(), "atrium"), names.end());
    EXPECT_NE(std::find(names.begin(), names.end(), "landscape"), names.end());
    auto grass = tl::makeBuiltinScene("grass");
    ASSERT_TRUE(grass.ok());
    EXPECT_EQ(grass->name, "landscape");
    auto bad = tl::makeBuiltinScene("nope");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().find("unknown built-in scene 'nope'"), std::string::npos);
}

}  // namespace
