// Helpers for the glTF tests: a tiny quad model written as .gltf (base64 data URI) or .glb,
// with knobs to break it in specific ways.
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace gltftest {

inline std::string base64(const std::vector<uint8_t>& data) {
    static const char* T = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < data.size(); i += 3) {
        uint32_t v = uint32_t(data[i]) << 16;
        if (i + 1 < data.size()) v |= uint32_t(data[i + 1]) << 8;
        if (i + 2 < data.size()) v |= data[i + 2];
        out += T[(v >> 18) & 63];
        out += T[(v >> 12) & 63];
        out += i + 1 < data.size() ? T[(v >> 6) & 63] : '=';
        out += i + 2 < data.size() ? T[v & 63] : '=';
    }
    return out;
}

// Quad (0,0,0) (1,0,0) (1,1,0) (0,1,0): 48 bytes of float positions then 6 u16 indices (12 bytes).
inline std::vector<uint8_t> quadBuffer(uint16_t badIndex = 0) {
    float pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    if (badIndex) idx[5] = badIndex;
    std::vector<uint8_t> b(60);
    std::memcpy(b.data(), pos, 48);
    std::memcpy(b.data() + 48, idx, 12);
    return b;
}

struct QuadOptions {
    std::string bufferUri;  // empty: data URI of quadBuffer(badIndex); "-": no uri (GLB BIN chunk)
    uint16_t badIndex = 0;
    uint64_t bufferLength = 60;
    uint64_t positionCount = 4;
    uint64_t positionViewLength = 48;
    std::string nodes = R"([{"children":[1],"translation":[10,0,0]},)"
                        R"({"mesh":0,"rotation":[0,0.70710678,0,0.70710678]},)"
                        R"({"mesh":0,"matrix":[2,0,0,0, 0,2,0,0, 0,0,2,0, 0,0,5,1]}])";
    std::string sceneNodes = "[0,2]";
    std::string materials = R"([{"name":"red","pbrMetallicRoughness":{"baseColorFactor":[1,0,0,1]}}])";
    std::string textures;   // JSON array or empty
    std::string images;     // JSON array or empty
    std::string extraPrimitives;  // appended to the primitive list (with a leading comma)
};

inline std::string quadJson(const QuadOptions& o) {
    std::string uri;
    if (o.bufferUri.empty()) uri = R"("uri":"data:application/octet-stream;base64,)" + base64(quadBuffer(o.badIndex)) + R"(",)";
    else if (o.bufferUri != "-") uri = R"("uri":")" + o.bufferUri + R"(",)";
    std::string j = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":)" + o.sceneNodes + "}],";
    j += R"("nodes":)" + o.nodes + ",";
    j += R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0})" + o.extraPrimitives + "]}],";
    j += R"("materials":)" + o.materials + ",";
    if (!o.textures.empty()) j += R"("textures":)" + o.textures + ",";
    if (!o.images.empty()) j += R"("images":)" + o.images + ",";
    j += R"("accessors":[{"bufferView":0,"componentType":5126,"count":)" + std::to_string(o.positionCount) +
         R"(,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}],)";
    j += R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" + std::to_string(o.positionViewLength) +
         R"(},{"buffer":0,"byteOffset":48,"byteLength":12}],)";
    j += R"("buffers":[{)" + uri + R"("byteLength":)" + std::to_string(o.bufferLength) + "}]}";
    return j;
}

inline std::vector<uint8_t> makeGlb(const std::string& json, const std::vector<uint8_t>& bin) {
    std::string js = json;
    while (js.size() % 4) js += ' ';
    std::vector<uint8_t> b;
    auto u32 = [&](uint32_t v) { for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i))); };
    uint32_t binLen = uint32_t((bin.size() + 3) & ~size_t(3));
    u32(0x46546C67);
    u32(2);
    u32(uint32_t(12 + 8 + js.size() + (bin.empty() ? 0 : 8 + binLen)));
    u32(uint32_t(js.size()));
    u32(0x4E4F534A);
    b.insert(b.end(), js.begin(), js.end());
    if (!bin.empty()) {
        u32(binLen);
        u32(0x004E4942);
        b.insert(b.end(), bin.begin(), bin.end());
        b.resize(b.size() + (binLen - bin.size()), 0);
    }
    return b;
}

inline std::string tempDir() {
    std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "tilelab_gltf_tests";
    std::filesystem::create_directories(dir);
    return dir.string();
}

inline std::string writeFile(const std::string& name, const std::string& content) {
    std::string path = tempDir() + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
}

inline std::string writeFile(const std::string& name, const std::vector<uint8_t>& content) {
    return writeFile(name, std::string(content.begin(), content.end()));
}

}  // namespace gltftest
