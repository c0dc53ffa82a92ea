#include <gtest/gtest.h>

#include <filesystem>

#include "GltfLoader.h"
#include "GltfTestUtil.h"

namespace {

using namespace gltftest;

const std::string ASSETS = TILELAB_SHARED_ASSETS;

struct Expected {
    const char* path;
    uint64_t triangles;
    size_t primitives;
    size_t materials;
    size_t images;  // base colour + normal images actually used
};

void checkModel(const Expected& e) {
    std::string path = ASSETS + "/" + e.path;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared asset missing: " << path;
    tl::Result<tl::SceneData> r = tl::loadGltf(path);
    ASSERT_TRUE(r.ok()) << r.error();
    const tl::SceneData& s = *r;
    EXPECT_EQ(s.drawnTriangles(), e.triangles);
    EXPECT_EQ(s.primitives.size(), e.primitives);
    EXPECT_EQ(s.materials.size(), e.materials);
    EXPECT_EQ(s.images.size(), e.images);
    EXPECT_TRUE(s.warnings.empty());
    EXPECT_TRUE(s.bounds.valid());
    ASSERT_NE(s.bookmark("bench"), nullptr);
    ASSERT_NE(s.bookmark("overview"), nullptr);
    EXPECT_GT(s.farPlane, s.nearPlane);
    for (const tl::Image& img : s.images) {
        EXPECT_EQ(img.rgba8.size(), size_t(img.width) * img.height * 4);
    }
    for (const tl::Material& m : s.materials) {
        if (m.baseColorTexture >= 0) {
            EXPECT_TRUE(s.images[m.baseColorTexture].srgb);
        }
        if (m.normalTexture >= 0) {
            EXPECT_FALSE(s.images[m.normalTexture].srgb);
        }
    }
    for (const tl::Vertex& v : s.vertices) {
        ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-2f);
        ASSERT_TRUE(v.tangent.w == 1.0f || v.tangent.w == -1.0f);
    }
}

TEST(GltfAssets, Sponza) {
    checkModel({"sponza/Sponza.gltf", 262267, 103, 25, 49});
    std::string path = ASSETS + "/sponza/Sponza.gltf";
    if (!std::filesystem::exists(path)) return;
    tl::SceneData s = *tl::loadGltf(path);
    EXPECT_EQ(s.vertices.size(), 146248u);
    EXPECT_FLOAT_EQ(s.suggestedLightRadius, 2.4f);
    const tl::CameraBookmark* bench = s.bookmark("bench");
    EXPECT_NEAR(bench->position.y - s.floorY, 1.7f, 0.05f);
    EXPECT_NEAR(bench->yawDeg, 90.0f, 5.0f);
    EXPECT_GT(s.bounds.size().x, 25.0f);  // node scale 0.008: metres
    EXPECT_LT(s.bounds.size().x, 35.0f);
    int masked = 0;
    for (const tl::Material& m : s.materials) masked += m.alphaMode == tl::AlphaMode::Mask;
    EXPECT_GT(masked, 0);
}

TEST(GltfAssets, BoxTexturedGltf) { checkModel({"BoxTextured/BoxTextured-glTF/BoxTextured.gltf", 12, 1, 1, 1}); }
TEST(GltfAssets, BoxTexturedGlb) { checkModel({"BoxTextured/BoxTextured-glTF-Binary/BoxTextured.glb", 12, 1, 1, 1}); }
TEST(GltfAssets, DamagedHelmet) { checkModel({"DamagedHelmet/glTF/DamagedHelmet.gltf", 15452, 1, 1, 2}); }
TEST(GltfAssets, DamagedHelmetGlb) { checkModel({"DamagedHelmet/glTF-Binary/DamagedHelmet.glb", 15452, 1, 1, 2}); }
TEST(GltfAssets, Suzanne) { checkModel({"Suzanne/glTF/Suzanne.gltf", 3936, 1, 1, 1}); }
TEST(GltfAssets, Cube) { checkModel({"Cube/Cube.gltf", 12, 1, 1, 1}); }

TEST(GltfAssets, FitTo) {
    std::string path = ASSETS + "/DamagedHelmet/glTF-Binary/DamagedHelmet.glb";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared asset missing: " << path;
    tl::SceneData s = *tl::loadGltf(path, {10.0f});
    glm::vec3 size = s.bounds.size();
    EXPECT_NEAR(glm::max(size.x, glm::max(size.y, size.z)), 10.0f, 1e-3f);
    EXPECT_NEAR(s.suggestedLightRadius, 0.3f, 1e-3f);
}

TEST(GltfHierarchy, WorldPositionsAndInstances) {
    std::string path = writeFile("hierarchy.gltf", quadJson({}));
    tl::Result<tl::SceneData> r = tl::loadGltf(path);
    ASSERT_TRUE(r.ok()) << r.error();
    const tl::SceneData& s = *r;
    ASSERT_EQ(s.primitives.size(), 1u);
    ASSERT_EQ(s.batches.size(), 1u);
    EXPECT_EQ(s.batches[0].instanceCount, 2u);  // one mesh, two nodes
    EXPECT_EQ(s.drawnTriangles(), 4u);
    // Node 1 = T(10,0,0) * Ry(90): local (1,0,0) -> (10,0,-1), (0,1,0) -> (10,1,0).
    const glm::mat4& a = s.instances[s.batches[0].firstInstance];
    glm::vec3 p1 = glm::vec3(a * glm::vec4(1, 0, 0, 1)), p3 = glm::vec3(a * glm::vec4(0, 1, 0, 1));
    EXPECT_NEAR(glm::distance(p1, glm::vec3(10, 0, -1)), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::distance(p3, glm::vec3(10, 1, 0)), 0.0f, 1e-5f);
    // Node 2 = matrix: scale 2, translate z 5.
    const glm::mat4& b = s.instances[s.batches[0].firstInstance + 1];
    EXPECT_NEAR(glm::distance(glm::vec3(b * glm::vec4(1, 1, 0, 1)), glm::vec3(2, 2, 5)), 0.0f, 1e-5f);
    EXPECT_NEAR(s.bounds.min.z, -1.0f, 1e-5f);
    EXPECT_NEAR(s.bounds.max.x, 10.0f, 1e-5f);
    // No NORMAL: flat normals (+Z for this quad); tangents generated without UVs are still unit.
    for (const tl::Vertex& v : s.vertices) {
        EXPECT_NEAR(glm::distance(v.normal, glm::vec3(0, 0, 1)), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(glm::vec3(v.tangent), v.normal), 0.0f, 1e-5f);
    }
    EXPECT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].baseColor, glm::vec4(1, 0, 0, 1));
}

TEST(GltfHierarchy, GlbWithBinChunk) {
    QuadOptions o;
    o.bufferUri = "-";
    std::string path = writeFile("quad.glb", makeGlb(quadJson(o), quadBuffer()));
    tl::Result<tl::SceneData> r = tl::loadGltf(path);
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r->drawnTriangles(), 4u);
    // Magic bytes decide, not the extension.
    std::string renamed = writeFile("quad_binary.gltf", makeGlb(quadJson(o), quadBuffer()));
    EXPECT_TRUE(tl::loadGltf(renamed).ok());
}

TEST(GltfHierarchy, NonTrianglePrimitivesAreSkippedWithAWarning) {
    QuadOptions o;
    o.extraPrimitives = R"(,{"attributes":{"POSITION":0},"mode":1})";
    tl::Result<tl::SceneData> r = tl::loadGltf(writeFile("lines.gltf", quadJson(o)));
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r->primitives.size(), 1u);
    ASSERT_EQ(r->warnings.size(), 1u);
    EXPECT_NE(r->warnings[0].find("not TRIANGLES"), std::string::npos) << r->warnings[0];
}

TEST(GltfHierarchy, DefaultMaterialWhenMissing) {
    QuadOptions o;
    o.materials = "[]";
    tl::Result<tl::SceneData> r = tl::loadGltf(writeFile("nomat.gltf", quadJson(o)));
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_EQ(r->materials.size(), 1u);
    EXPECT_EQ(r->primitives[0].material, 0);
}

}  // namespace
