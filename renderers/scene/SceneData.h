// SceneData: everything a renderer needs to draw a scene, held on the CPU, GL-free.
//
//   vertices/indices   one shared vertex and index pool for the whole scene
//   primitives         index ranges into the pool, each with one material
//   batches            "draw primitive P with instances [first, first+count)"
//   instances          world transforms (column-major mat4), referenced by batches
//   materials/images   base colour and normal textures; images are RGBA8, srgb marks colour data
//
// Procedural scenes (atrium, landscape) and glTF files produce the same structure, so
// every renderer and every test sees one format. Uploading to GL lives in renderers/.
#pragma once
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace tl {

struct Aabb {
    glm::vec3 min{std::numeric_limits<float>::max()};
    glm::vec3 max{-std::numeric_limits<float>::max()};
    void extend(const glm::vec3& p) { min = glm::min(min, p); max = glm::max(max, p); }
    void extend(const Aabb& b) { if (b.valid()) { extend(b.min); extend(b.max); } }
    bool valid() const { return min.x <= max.x && min.y <= max.y && min.z <= max.z; }
    glm::vec3 center() const { return (min + max) * 0.5f; }
    glm::vec3 size() const { return max - min; }
    Aabb transformed(const glm::mat4& m) const;  // AABB of the 8 transformed corners
};

struct Vertex {
    glm::vec3 position{0};
    glm::vec3 normal{0, 1, 0};
    glm::vec2 uv{0};
    glm::vec4 tangent{1, 0, 0, 1};  // xyz tangent, w = bitangent sign (glTF convention)
};
static_assert(sizeof(Vertex) == 48, "Vertex layout is relied on by the GL vertex format");

enum class AlphaMode : uint8_t { Opaque, Mask, Blend };

struct Image {
    std::string name;
    int width = 0;
    int height = 0;
    bool srgb = true;            // colour data (base colour) vs linear data (normal maps)
    std::vector<uint8_t> rgba8;  // width*height*4 bytes, first row = top of the image (glTF/PNG order)
};

struct Material {
    std::string name;
    glm::vec4 baseColor{1.0f};     // linear RGBA factor, multiplies the texture
    int baseColorTexture = -1;     // index into SceneData::images, -1 = none
    int normalTexture = -1;        // index into SceneData::images, -1 = none
    float normalScale = 1.0f;
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
    float specular = 0.25f;        // Blinn-Phong specular strength
    float shininess = 32.0f;       // Blinn-Phong exponent
};

struct Primitive {
    uint32_t firstIndex = 0;   // into SceneData::indices
    uint32_t indexCount = 0;
    int32_t baseVertex = 0;    // added to each index
    uint32_t vertexCount = 0;
    int material = 0;          // into SceneData::materials (always valid)
    Aabb localBounds;          // in the primitive's own space (before instance transform)
};

struct DrawBatch {
    uint32_t primitive = 0;     // into SceneData::primitives
    uint32_t firstInstance = 0; // into SceneData::instances
    uint32_t instanceCount = 1;
};

struct CameraBookmark {
    std::string name;
    glm::vec3 position{0};
    float yawDeg = 0;     // 0 = looking down -Z, positive turns towards +X... see Camera.h
    float pitchDeg = 0;   // positive looks up
    float fovYDeg = 60;
};

struct SceneData {
    std::string name;
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    std::vector<Image> images;
    std::vector<Material> materials;
    std::vector<Primitive> primitives;
    std::vector<glm::mat4> instances;
    std::vector<DrawBatch> batches;
    Aabb bounds;                  // world bounds of everything drawn
    float floorY = 0.0f;          // height of the main walkable surface (light distribution "floor")
    float nearPlane = 0.1f;
    float farPlane = 500.0f;
    float suggestedLightRadius = 2.0f;  // world units; what "--light-radius" means depends on scale
    std::vector<CameraBookmark> bookmarks;  // always contains "bench"
    std::vector<std::string> warnings;      // non-fatal problems met while loading (shown to users)

    uint64_t drawnTriangles() const;  // sum over batches of indexCount/3 * instanceCount
    uint64_t instanceCount() const;   // sum over batches of instanceCount
    const CameraBookmark* bookmark(const std::string& name) const;
};

}  // namespace tl
