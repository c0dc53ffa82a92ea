#include "GltfLoader.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <stb_image.h>

#include "GltfConvert.h"
#include "MeshBuilder.h"

namespace tl {

namespace {

constexpr uint64_t MAX_FILE_BYTES = uint64_t(2) << 30;  // 2 GiB
constexpr uint32_t GLB_MAGIC = 0x46546C67, GLB_JSON = 0x4E4F534A, GLB_BIN = 0x004E4942;

// The path as shown to users: bytes that are not valid UTF-8 become \xNN.
std::string displayPath(const std::string& path) {
    std::string out;
    for (size_t i = 0; i < path.size();) {
        unsigned char c = static_cast<unsigned char>(path[i]);
        size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        bool ok = len > 0 && i + len <= path.size();
        for (size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(path[i + k]) >> 6) == 0x2;
        if (ok && c >= 0x20 && c != 0x7F) {
            out.append(path, i, len);
            i += len;
        } else {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02X", c);
            out += buf;
            ++i;
        }
    }
    return out;
}

// First line of a (possibly multi-line) library message, trimmed.
std::string oneLine(const std::string& s) {
    size_t b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "unknown error";
    size_t e = s.find_first_of("\r\n", b);
    std::string line = s.substr(b, e == std::string::npos ? std::string::npos : e - b);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    return line;
}

Error fileError(const std::string& path, const std::string& problem) {
    return makeError("'" + displayPath(path) + "': " + problem);
}

Result<std::vector<uint8_t>> readFile(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        return makeError("cannot open '" + displayPath(path) + "': " + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) return makeError("cannot open '" + displayPath(path) + "': Is a directory");
    if (!S_ISREG(st.st_mode)) return fileError(path, "not a regular file");
    if (st.st_size == 0) return fileError(path, "empty file");
    if (uint64_t(st.st_size) > MAX_FILE_BYTES) return fileError(path, "file too large (over 2 GiB)");
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return makeError("cannot open '" + displayPath(path) + "': " + std::strerror(errno));
    std::vector<uint8_t> bytes(size_t(st.st_size));
    size_t got = std::fread(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
    if (got != bytes.size()) return fileError(path, "read error");
    return bytes;
}

uint32_t readU32(const std::vector<uint8_t>& b, size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}

// Checks the GLB container before tinygltf sees it; "" when fine.
std::string checkGlb(const std::vector<uint8_t>& b) {
    if (b.size() < 20) return "truncated .glb (" + std::to_string(b.size()) + " bytes, smaller than its headers)";
    uint32_t version = readU32(b, 4), length = readU32(b, 8);
    if (version != 2) return "unsupported .glb container version " + std::to_string(version) + " (expected 2)";
    if (length > b.size())
        return "truncated .glb: the header says " + std::to_string(length) + " bytes but the file has " +
               std::to_string(b.size());
    if (length < 20) return "truncated .glb: declared length " + std::to_string(length) + " is smaller than its headers";
    uint32_t jsonLen = readU32(b, 12), jsonType = readU32(b, 16);
    if (jsonType != GLB_JSON) return "invalid .glb: the first chunk is not JSON";
    if (uint64_t(jsonLen) + 20 > length)
        return "truncated .glb: the JSON chunk (" + std::to_string(jsonLen) + " bytes) runs past the end of the file";
    uint64_t next = 20 + uint64_t(jsonLen);
    next = (next + 3) & ~uint64_t(3);
    if (next + 8 <= length) {
        uint32_t binLen = readU32(b, size_t(next)), binType = readU32(b, size_t(next + 4));
        if (binType == GLB_BIN && next + 8 + binLen > length)
            return "truncated .glb: the BIN chunk (" + std::to_string(binLen) + " bytes) runs past the end of the file";
    } else if (next < length && length - next < 8) {
        return "truncated .glb: incomplete chunk header after the JSON chunk";
    }
    return "";
}

enum class Container { Binary, Json, Unknown };

Container detect(const std::vector<uint8_t>& b) {
    if (b.size() >= 4 && readU32(b, 0) == GLB_MAGIC) return Container::Binary;
    size_t i = 0;
    if (b.size() >= 3 && b[0] == 0xEF && b[1] == 0xBB && b[2] == 0xBF) i = 3;  // UTF-8 BOM
    while (i < b.size() && std::isspace(b[i])) ++i;
    return i < b.size() && b[i] == '{' ? Container::Json : Container::Unknown;
}

// Image size from its header without decoding. PNG is read directly (stb refuses to report
// sizes it would not decode, e.g. over 2^30 bytes); other formats through stbi_info.
bool imageHeaderSize(const unsigned char* bytes, int size, uint64_t& w, uint64_t& h) {
    static const unsigned char PNG_SIG[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    auto be32 = [&](int at) { return uint64_t(bytes[at]) << 24 | uint64_t(bytes[at + 1]) << 16 | uint64_t(bytes[at + 2]) << 8 | bytes[at + 3]; };
    if (size >= 24 && std::memcmp(bytes, PNG_SIG, 8) == 0 && std::memcmp(bytes + 12, "IHDR", 4) == 0) {
        w = be32(16);
        h = be32(20);
        return true;
    }
    int iw = 0, ih = 0, comp = 0;
    if (!stbi_info_from_memory(bytes, size, &iw, &ih, &comp)) return false;
    w = uint64_t(iw);
    h = uint64_t(ih);
    return true;
}

// Image callback: refuses absurd sizes from the header, before decoding, then lets tinygltf decode.
bool checkedImageLoader(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int reqW,
                        int reqH, const unsigned char* bytes, int size, void*) {
    uint64_t w = 0, h = 0;
    if (imageHeaderSize(bytes, size, w, h) && (w > GLTF_MAX_IMAGE_SIDE || h > GLTF_MAX_IMAGE_SIDE)) {
        if (err)
            *err += "image " + std::to_string(index) + " is " + std::to_string(w) + "x" + std::to_string(h) +
                    " pixels, larger than " + std::to_string(GLTF_MAX_IMAGE_SIDE) + " px a side\n";
        return false;
    }
    return tinygltf::LoadImageData(image, index, err, warn, reqW, reqH, bytes, size, nullptr);
}

// Buffer and image files through tinygltf: only regular files are read (a folder's size read as
// a file's made tinygltf allocate ~2^63 bytes: bad_alloc; a FIFO blocked forever).
bool regularFileReader(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
        if (err) *err += "'" + path + "' is not a regular file (" + (S_ISDIR(st.st_mode) ? "a folder" : "a device, FIFO or socket") + ")\n";
        return false;
    }
    return tinygltf::ReadWholeFile(out, err, path, user);
}

// (tinygltf's own FileExists opens the file: on a FIFO that blocks until a writer comes)
bool statFileExists(const std::string& path, void*) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0;
}

// Rewrites tinygltf's messages into ours where we recognise them.
std::string explainTinyGltf(const std::string& err) {
    std::string line = oneLine(err);
    const std::string notFound = "File not found : ";
    if (size_t at = err.find(notFound); at != std::string::npos)
        return "missing buffer file '" + oneLine(err.substr(at + notFound.size())) + "'";
    if (err.find("json") != std::string::npos || err.find("JSON") != std::string::npos)
        return "JSON syntax error: " + line;
    return line;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

std::string fileName(const std::string& path) {
    size_t slash = path.find_last_of("/\\");
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string baseDir(const std::string& path) {
    size_t slash = path.find_last_of("/\\");
    return slash == std::string::npos ? std::string(".") : path.substr(0, slash + 1);
}

// Returns the scale applied (1 when none).
float fitToSize(SceneData& scene, float fitTo) {
    float extent = glm::max(scene.bounds.size().x, glm::max(scene.bounds.size().y, scene.bounds.size().z));
    if (fitTo <= 0.0f || !(extent > 0.0f) || !std::isfinite(extent)) return 1.0f;
    glm::mat4 s = glm::mat4(1.0f);
    float k = fitTo / extent;
    s[0][0] = s[1][1] = s[2][2] = k;
    for (glm::mat4& m : scene.instances) m = s * m;
    computeSceneBounds(scene);
    return k;
}

// Generic viewpoints from the bounds, near/far and light radius from the size.
void frameScene(SceneData& scene) {
    const Aabb& b = scene.bounds;
    glm::vec3 size = b.size(), c = b.center();
    float extent = glm::max(size.x, glm::max(size.y, size.z)), diag = glm::length(size);
    if (!(extent > 0.0f)) extent = diag = 1.0f;
    scene.floorY = b.min.y;
    scene.nearPlane = glm::max(1e-4f, diag / 400.0f);
    scene.farPlane = diag * 4.0f;
    scene.suggestedLightRadius = 0.03f * extent;
    float back = 0.5f * size.z + 0.9f * glm::max(size.x, size.y);  // in front (+Z), looking at the centre
    scene.bookmarks.push_back(lookAtBookmark("bench", c + glm::vec3(0, size.y * 0.1f, back), c));
    scene.bookmarks.push_back(lookAtBookmark("overview", c + glm::vec3(0.35f * diag, 0.9f * diag, 0.6f * diag), c));
}

// Crytek Sponza (node scale 0.008 -> metres; the courtyard floor is at y = 0, x in [-11.4, 10.4],
// z in [-5.2, 4.7], with a ground plane below at -0.92): the thesis's fixed spot at the west end of
// the courtyard floor, eye height 1.7 m, looking east down its length. `k` = the fitTo scale.
void frameSponza(SceneData& scene, float k) {
    scene.floorY = 0.0f;
    scene.suggestedLightRadius = 2.4f * k;
    scene.nearPlane = 0.1f * k;
    scene.farPlane = 100.0f * k;
    CameraBookmark bench = lookAtBookmark("bench", glm::vec3(-10.0f, 1.7f, -0.25f) * k, glm::vec3(10.4f, 2.3f, -0.25f) * k);
    for (CameraBookmark& bm : scene.bookmarks)
        if (bm.name == "bench") bm = bench;
}

// The deepest nesting of [ and { in JSON text (strings skipped): tinygltf parses `extras` and
// `extensions` recursively, so a value nested 100,000 deep overflowed the stack.
constexpr int GLTF_MAX_JSON_DEPTH = 128;
int jsonDepth(const uint8_t* p, size_t n) {
    int depth = 0, deepest = 0;
    bool inString = false;
    for (size_t i = 0; i < n; ++i) {
        const uint8_t c = p[i];
        if (inString) {
            if (c == '\\') ++i;
            else if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
            if (deepest > GLTF_MAX_JSON_DEPTH) return deepest;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return deepest;
}

Result<tinygltf::Model> parse(const std::string& path, const std::vector<uint8_t>& bytes) {
    Container kind = detect(bytes);
    if (kind == Container::Unknown) return fileError(path, "not a glTF file (no 'glTF' binary magic and not JSON)");
    if (kind == Container::Binary)
        if (std::string problem = checkGlb(bytes); !problem.empty()) return fileError(path, problem);
    {
        // (.glb: its JSON chunk, which checkGlb found inside the file)
        const size_t at = kind == Container::Binary ? 20 : 0;
        const size_t n = kind == Container::Binary ? size_t(readU32(bytes, 12)) : bytes.size();
        if (jsonDepth(bytes.data() + at, std::min(n, bytes.size() - at)) > GLTF_MAX_JSON_DEPTH)
            return fileError(path, "its JSON is nested deeper than " + std::to_string(GLTF_MAX_JSON_DEPTH) + " levels");
    }
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&checkedImageLoader, nullptr);
    loader.SetFsCallbacks({&statFileExists, &tinygltf::ExpandFilePath, &regularFileReader, &tinygltf::WriteWholeFile, nullptr});
    tinygltf::Model model;
    std::string err, warn;
    bool ok = false;
    try {
        if (kind == Container::Binary)
            ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), baseDir(path));
        else
            ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                            unsigned(bytes.size()), baseDir(path));
    } catch (const std::exception& e) {
        return fileError(path, std::string("glTF parse failure: ") + e.what());
    }
    if (!ok) return fileError(path, explainTinyGltf(err.empty() ? warn : err));
    return model;
}

}  // namespace

Result<SceneData> loadGltf(const std::string& path, const GltfLoadOptions& options) {
    Result<std::vector<uint8_t>> bytes = readFile(path);
    if (!bytes) return makeError(bytes.error());
    Result<tinygltf::Model> model = parse(path, *bytes);
    if (!model) return makeError(model.error());
    Result<SceneData> scene = [&]() -> Result<SceneData> {
        try {
            return convertGltfModel(*model);
        } catch (const std::bad_alloc&) {
            return makeError("out of memory");
        }
    }();
    if (!scene) return fileError(path, scene.error());
    scene->name = fileName(path);
    float k = fitToSize(*scene, options.fitTo);
    frameScene(*scene);
    if (lower(fileName(path)).find("sponza") != std::string::npos) frameSponza(*scene, k);
    return scene;
}

}  // namespace tl
