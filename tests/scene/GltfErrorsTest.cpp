// Broken inputs: each gives a one-line error naming the file and the problem, never a crash.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>

#include <stb/stb_image_write.h>

#include "GltfLoader.h"
#include <limits>

#include "GltfTestUtil.h"

namespace {

using namespace gltftest;

// Loads `path`, expects failure with every substring in `parts` and the file name.
void expectError(const std::string& path, std::initializer_list<const char*> parts) {
    tl::Result<tl::SceneData> r = tl::loadGltf(path);
    ASSERT_FALSE(r.ok()) << path << " loaded but should not";
    const std::string& e = r.error();
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    std::string name = std::filesystem::path(path).filename().string();
    EXPECT_NE(e.find(name), std::string::npos) << e;
    for (const char* p : parts) EXPECT_NE(e.find(p), std::string::npos) << "'" << p << "' not in: " << e;
}

std::string errorOf(const QuadOptions& o, const std::string& name) { return writeFile(name, quadJson(o)); }

TEST(GltfErrors, MissingFile) {
    std::string path = tempDir() + "/does_not_exist.gltf";
    tl::Result<tl::SceneData> r = tl::loadGltf(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), "cannot open '" + path + "': No such file or directory");
}

TEST(GltfErrors, Directory) { expectError(tempDir(), {"cannot open", "Is a directory"}); }
TEST(GltfErrors, EmptyFile) { expectError(writeFile("empty.gltf", std::string()), {"empty file"}); }
TEST(GltfErrors, NotGltf) { expectError(writeFile("notes.gltf", "hello, not a model\n"), {"not a glTF file"}); }
TEST(GltfErrors, JsonSyntax) {
    expectError(writeFile("syntax.gltf", R"({"asset": {"version": "2.0"}, "nodes": [ )"), {"JSON syntax error"});
}

TEST(GltfErrors, NonUtf8Path) {
    std::string path = tempDir() + "/bad\xff\xfe name.gltf";
    tl::Result<tl::SceneData> r = tl::loadGltf(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().find("cannot open"), std::string::npos);
    EXPECT_NE(r.error().find("bad\\xFF\\xFE name.gltf"), std::string::npos) << r.error();
}

TEST(GltfErrors, TruncatedGlb) {
    QuadOptions o;
    o.bufferUri = "-";
    std::vector<uint8_t> glb = makeGlb(quadJson(o), quadBuffer());
    std::vector<uint8_t> cut(glb.begin(), glb.end() - 30);
    expectError(writeFile("cut.glb", cut), {"truncated .glb"});
    std::vector<uint8_t> tiny(glb.begin(), glb.begin() + 10);
    expectError(writeFile("tiny.glb", tiny), {"truncated .glb"});
    // Header intact but the JSON chunk claims more than the file holds.
    std::vector<uint8_t> lie = glb;
    lie[12] = 0xFF;
    lie[13] = 0xFF;
    expectError(writeFile("lie.glb", lie), {"truncated .glb", "JSON chunk"});
}

TEST(GltfErrors, AccessorOutOfRange) {
    QuadOptions o;
    o.positionCount = 100;
    expectError(errorOf(o, "accessor.gltf"), {"accessor 0", "out of range", "bufferView 0"});
}

TEST(GltfErrors, BufferViewPastBufferEnd) {
    QuadOptions o;
    o.positionViewLength = 4000;
    o.bufferLength = 60;
    expectError(errorOf(o, "view.gltf"), {"bufferView 0", "past the end of buffer 0"});
}

TEST(GltfErrors, IndexOutOfRange) {
    QuadOptions o;
    o.badIndex = 7;
    expectError(errorOf(o, "index.gltf"), {"index 7", ">= vertex count 4"});
}

TEST(GltfErrors, MissingBufferFile) {
    QuadOptions o;
    o.bufferUri = "nothere.bin";
    expectError(errorOf(o, "nobuffer.gltf"), {"missing buffer file", "nothere.bin"});
}

TEST(GltfErrors, MissingImageFile) {
    QuadOptions o;
    o.materials = R"([{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}])";
    o.textures = R"([{"source":0}])";
    o.images = R"([{"uri":"nothere.png"}])";
    expectError(errorOf(o, "noimage.gltf"), {"missing image file", "nothere.png"});
}

TEST(GltfErrors, AbsurdCount) {
    QuadOptions o;
    o.positionCount = uint64_t(1) << 29;
    expectError(errorOf(o, "absurd.gltf"), {"claims 536870912 elements"});
}

TEST(GltfErrors, HugeImageRefusedBeforeDecoding) {
    // A PNG signature and IHDR claiming 20000 x 20000 RGBA (no pixel data at all).
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                                0, 0, 0x4E, 0x20, 0, 0, 0x4E, 0x20, 8, 6, 0, 0, 0, 0, 0, 0, 0};
    QuadOptions o;
    o.materials = R"([{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}])";
    o.textures = R"([{"source":0}])";
    o.images = R"([{"uri":"data:image/png;base64,)" + base64(png) + R"("}])";
    expectError(errorOf(o, "hugeimage.gltf"), {"20000x20000", "larger than 16384"});
}

TEST(GltfErrors, NodeCycle) {
    QuadOptions o;
    o.nodes = R"([{"children":[1]},{"children":[0],"mesh":0}])";
    o.sceneNodes = "[0]";
    expectError(errorOf(o, "cycle.gltf"), {"cycle"});
}

TEST(GltfErrors, HierarchyExpandingToMillionsOfInstances) {
    // Each node lists the next twice: 2^30 instances of one quad from 31 nodes.
    QuadOptions o;
    o.nodes = "[";
    for (int i = 0; i < 30; ++i) o.nodes += "{\"children\":[" + std::to_string(i + 1) + "," + std::to_string(i + 1) + "]},";
    o.nodes += "{\"mesh\":0}]";
    o.sceneNodes = "[0]";
    expectError(errorOf(o, "doubling.gltf"), {"more than", "instances"});
}

TEST(GltfErrors, NonFiniteOrOutOfRangeGeometry) {
    // A node transform that overflows, a scale that puts the quad 1e30 across, a zero scale.
    QuadOptions o;
    o.sceneNodes = "[0]";
    o.nodes = R"([{"mesh":0,"matrix":[1e308,0,0,0, 0,1e308,0,0, 0,0,1e308,0, 0,0,0,1]},{"mesh":0}])";
    o.sceneNodes = "[0]";
    expectError(errorOf(o, "bigmatrix.gltf"), {"node 0", "not finite"});
    o.nodes = R"([{"mesh":0,"scale":[1e30,1e30,1e30]}])";
    expectError(errorOf(o, "scale1e30.gltf"), {"units across", "out of range"});
    o.nodes = R"([{"mesh":0,"scale":[0,0,0]}])";
    expectError(errorOf(o, "zeroscale.gltf"), {"no extent"});
    // A vertex at infinity, and one that is NaN (the quad's triangles would vanish: a black image).
    for (float bad : {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()}) {
        std::vector<uint8_t> b = quadBuffer();
        std::memcpy(b.data() + 4, &bad, 4);   // vertex 0's y
        writeFile("badpos.bin", b);
        QuadOptions q;
        q.bufferUri = "badpos.bin";
        expectError(errorOf(q, "badpos.gltf"), {"POSITION element 0 is not finite"});
    }
}

TEST(GltfErrors, DeeplyNestedExtrasRefused) {
    // tinygltf parses extras recursively: 100,000 levels overflowed the stack.
    std::string json = quadJson({});
    json.insert(json.rfind('}'), ",\"extras\":" + std::string(100000, '[') + std::string(100000, ']'));
    expectError(writeFile("deep-extras.gltf", json), {"nested deeper than 128 levels"});
}

TEST(GltfErrors, RequiredExtensionRefused) {
    std::string json = quadJson({});
    json.insert(json.rfind('}'), R"(,"extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"])");
    expectError(writeFile("draco.gltf", json), {"requires the glTF extension 'KHR_draco_mesh_compression'"});
}

TEST(GltfErrors, GarbageNeverCrashes) {
    // Flip bytes all over a valid .glb; every result must be a clean success or a clean error.
    QuadOptions o;
    o.bufferUri = "-";
    std::vector<uint8_t> glb = makeGlb(quadJson(o), quadBuffer());
    for (size_t i = 0; i < glb.size(); i += 7) {
        std::vector<uint8_t> bad = glb;
        bad[i] ^= 0x5A;
        tl::Result<tl::SceneData> r = tl::loadGltf(writeFile("fuzz.glb", bad));
        if (!r.ok()) {
            EXPECT_EQ(r.error().find('\n'), std::string::npos) << r.error();
        }
    }
}

TEST(GltfErrors, WrongNumbersNeverCrash) {
    // Every number in the JSON in turn made large (indices, counts, offsets, strides, types).
    std::string json = quadJson({});
    size_t dataUri = json.find("base64,"), dataEnd = json.find('"', dataUri);
    for (size_t i = 0; i < json.size(); ++i) {
        if (!std::isdigit(static_cast<unsigned char>(json[i])) || (i > dataUri && i < dataEnd)) continue;
        for (const char* value : {"9", "99999", "-1"}) {
            std::string bad = json.substr(0, i) + value + json.substr(i + 1);
            tl::Result<tl::SceneData> r = tl::loadGltf(writeFile("numbers.gltf", bad));
            if (!r.ok()) {
                EXPECT_EQ(r.error().find('\n'), std::string::npos) << r.error();
            }
        }
    }
}

TEST(GltfImages, SharedImageIsDuplicatedForColourAndData) {
    uint8_t pixels[4 * 4 * 3];
    for (int i = 0; i < 48; ++i) pixels[i] = uint8_t(i * 5);
    std::vector<uint8_t> png;
    stbi_write_png_to_func(
        [](void* ctx, void* data, int size) {
            auto* out = static_cast<std::vector<uint8_t>*>(ctx);
            out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
        },
        &png, 4, 4, 3, pixels, 12);
    ASSERT_FALSE(png.empty());
    writeFile("rgb.png", png);
    QuadOptions o;
    o.materials = R"([{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}},"normalTexture":{"index":0},)"
                  R"("alphaMode":"MASK","alphaCutoff":0.25,"doubleSided":true}])";
    o.textures = R"([{"source":0}])";
    o.images = R"([{"uri":"rgb.png"}])";
    tl::Result<tl::SceneData> r = tl::loadGltf(writeFile("shared.gltf", quadJson(o)));
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_EQ(r->images.size(), 2u);
    const tl::Material& m = r->materials[0];
    EXPECT_TRUE(r->images[m.baseColorTexture].srgb);
    EXPECT_FALSE(r->images[m.normalTexture].srgb);
    EXPECT_EQ(m.alphaMode, tl::AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alphaCutoff, 0.25f);
    EXPECT_TRUE(m.doubleSided);
    const tl::Image& img = r->images[0];
    ASSERT_EQ(img.rgba8.size(), 4u * 4u * 4u);
    EXPECT_EQ(img.rgba8[4 + 0], 15);  // pixel 1 = bytes 3..5 of the RGB input, alpha 255 added
    EXPECT_EQ(img.rgba8[4 + 3], 255);
}

}  // namespace
