#include "GltfConvert.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <utility>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "GltfLoader.h"
#include "MeshBuilder.h"

namespace tl {

namespace {

constexpr int MAX_NODE_DEPTH = 256;
// Node visits / mesh instances the hierarchy may expand to: a node listed twice as a child at
// every level doubles them (30 levels: 2^30 instances of one mesh in a 1.5 KB file).
constexpr size_t MAX_NODE_VISITS = size_t(1) << 22, MAX_MESH_INSTANCES = size_t(1) << 20;
// Largest scene extent accepted (model units): past it a stray vertex or transform is far more
// likely than a scene (1e30 framed the camera on nothing: a black image).
constexpr float MAX_SCENE_EXTENT = 1e9f;

std::string str(uint64_t v) { return std::to_string(v); }

// A validated, strided window into a buffer: element i starts at data + i * stride.
struct AccessorView {
    const uint8_t* data = nullptr;  // nullptr: no bufferView, all elements are zero
    size_t stride = 0;
    size_t count = 0;
    int componentType = 0;
    int components = 0;
    bool normalized = false;
};

int componentSize(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

int componentCount(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        default: return 0;  // matrices are not vertex attributes we read
    }
}

Result<AccessorView> viewAccessor(const tinygltf::Model& m, int index, const std::string& what, int wantComponents) {
    if (index < 0 || size_t(index) >= m.accessors.size())
        return makeError(what + " uses accessor " + std::to_string(index) + ", but the file has " +
                         str(m.accessors.size()) + " accessors");
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    std::string name = "accessor " + std::to_string(index) + " (" + what + ")";
    AccessorView v;
    v.count = a.count;
    v.componentType = a.componentType;
    v.components = componentCount(a.type);
    v.normalized = a.normalized;
    int csize = componentSize(a.componentType);
    if (csize == 0 || v.components == 0)
        return makeError(name + " has an unsupported component type " + std::to_string(a.componentType) +
                         " or type " + std::to_string(a.type));
    if (wantComponents > 0 && v.components != wantComponents)
        return makeError(name + " has " + std::to_string(v.components) + " components, expected " +
                         std::to_string(wantComponents));
    if (uint64_t(a.count) > GLTF_MAX_ELEMENTS)
        return makeError(name + " claims " + str(a.count) + " elements (limit " + str(GLTF_MAX_ELEMENTS) + ")");
    if (a.sparse.isSparse) return makeError(name + " is a sparse accessor, which is not supported");
    size_t elemSize = size_t(csize) * size_t(v.components);
    if (a.bufferView < 0) return v;  // all zeros
    if (size_t(a.bufferView) >= m.bufferViews.size())
        return makeError(name + " uses bufferView " + std::to_string(a.bufferView) + ", but the file has " +
                         str(m.bufferViews.size()));
    const tinygltf::BufferView& bv = m.bufferViews[size_t(a.bufferView)];
    std::string bvName = "bufferView " + std::to_string(a.bufferView);
    if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size())
        return makeError(bvName + " uses buffer " + std::to_string(bv.buffer) + ", but the file has " +
                         str(m.buffers.size()));
    const tinygltf::Buffer& buf = m.buffers[size_t(bv.buffer)];
    uint64_t bvEnd = uint64_t(bv.byteOffset) + uint64_t(bv.byteLength);
    if (bvEnd > buf.data.size())
        return makeError(bvName + " extends past the end of buffer " + std::to_string(bv.buffer) + " (offset " +
                         str(bv.byteOffset) + " + length " + str(bv.byteLength) + " > " + str(buf.data.size()) +
                         " bytes)");
    v.stride = bv.byteStride ? bv.byteStride : elemSize;
    if (v.stride < elemSize)
        return makeError(bvName + " has byteStride " + str(bv.byteStride) + ", smaller than " + name +
                         "'s element size " + str(elemSize));
    if (v.count > 0) {
        uint64_t need = uint64_t(a.byteOffset) + uint64_t(v.stride) * (v.count - 1) + elemSize;
        if (need > bv.byteLength)
            return makeError(name + " is out of range: it reads past the end of " + bvName + " (needs " + str(need) +
                             " bytes, has " + str(bv.byteLength) + ")");
    }
    v.data = buf.data.data() + bv.byteOffset + a.byteOffset;
    return v;
}

float readComponent(const uint8_t* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? float(*p) / 255.0f : float(*p);
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            float f = float(int8_t(*p));
            return normalized ? std::max(f / 127.0f, -1.0f) : f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t u; std::memcpy(&u, p, 2);
            return normalized ? float(u) / 65535.0f : float(u);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t s; std::memcpy(&s, p, 2);
            return normalized ? std::max(float(s) / 32767.0f, -1.0f) : float(s);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t u; std::memcpy(&u, p, 4); return float(u); }
        default: return 0.0f;
    }
}

glm::vec4 readElement(const AccessorView& v, size_t i) {
    glm::vec4 out(0.0f);
    if (!v.data) return out;
    const uint8_t* p = v.data + i * v.stride;
    int csize = componentSize(v.componentType);
    for (int c = 0; c < v.components; ++c) out[c] = readComponent(p + c * csize, v.componentType, v.normalized);
    return out;
}

uint32_t readIndex(const AccessorView& v, size_t i) {
    if (!v.data) return 0;
    const uint8_t* p = v.data + i * v.stride;
    switch (v.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t u; std::memcpy(&u, p, 2); return u; }
        default: { uint32_t u; std::memcpy(&u, p, 4); return u; }
    }
}

glm::mat4 nodeMatrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        float f[16];
        for (int i = 0; i < 16; ++i) f[i] = float(n.matrix[size_t(i)]);
        return glm::make_mat4(f);  // glTF and glm are both column-major
    }
    glm::mat4 m(1.0f);
    if (n.translation.size() == 3)
        m[3] = glm::vec4(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]), 1.0f);
    if (n.rotation.size() == 4) {
        glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
        float len = glm::length(q);
        if (len > 1e-12f) m = m * glm::mat4_cast(q / len);
    }
    if (n.scale.size() == 3) {
        for (int c = 0; c < 3; ++c) m[c] *= float(n.scale[size_t(c)]);
    }
    return m;
}

// Converts materials and the images they use; an image used as colour and as data is duplicated.
class MaterialConverter {
public:
    MaterialConverter(const tinygltf::Model& model, SceneData& scene) : mModel(model), mScene(scene) {}

    Result<bool> convertAll() {
        for (size_t i = 0; i < mModel.materials.size(); ++i) {
            Result<Material> m = convert(mModel.materials[i], int(i));
            if (!m) return makeError(m.error());
            mScene.materials.push_back(std::move(*m));
        }
        return true;
    }

private:
    Result<Material> convert(const tinygltf::Material& src, int index) {
        Material m;
        m.name = src.name.empty() ? "material" + std::to_string(index) : src.name;
        const auto& pbr = src.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() == 4)
            m.baseColor = glm::vec4(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
                                    float(pbr.baseColorFactor[2]), float(pbr.baseColorFactor[3]));
        Result<int> base = image(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, true, m.name);
        if (!base) return makeError(base.error());
        m.baseColorTexture = *base;
        Result<int> normal = image(src.normalTexture.index, src.normalTexture.texCoord, false, m.name);
        if (!normal) return makeError(normal.error());
        m.normalTexture = *normal;
        m.normalScale = float(src.normalTexture.scale);
        if (src.alphaMode == "MASK") m.alphaMode = AlphaMode::Mask;
        else if (src.alphaMode == "BLEND") m.alphaMode = AlphaMode::Blend;
        else m.alphaMode = AlphaMode::Opaque;
        m.alphaCutoff = float(src.alphaCutoff);
        m.doubleSided = src.doubleSided;
        return m;
    }

    Result<int> image(int textureIndex, int texCoord, bool srgb, const std::string& material) {
        if (textureIndex < 0) return -1;
        if (size_t(textureIndex) >= mModel.textures.size())
            return makeError("material '" + material + "' uses texture " + std::to_string(textureIndex) +
                             ", but the file has " + str(mModel.textures.size()));
        if (texCoord != 0)
            mScene.warnings.push_back("material '" + material + "': texCoord " + std::to_string(texCoord) +
                                      " is not supported, TEXCOORD_0 is used");
        int source = mModel.textures[size_t(textureIndex)].source;
        if (source < 0) return -1;
        if (size_t(source) >= mModel.images.size())
            return makeError("texture " + std::to_string(textureIndex) + " uses image " + std::to_string(source) +
                             ", but the file has " + str(mModel.images.size()));
        auto key = std::make_pair(source, srgb);
        if (auto it = mMap.find(key); it != mMap.end()) return it->second;
        Result<Image> img = convertImage(mModel.images[size_t(source)], source, srgb);
        if (!img) return makeError(img.error());
        mScene.images.push_back(std::move(*img));
        int idx = int(mScene.images.size() - 1);
        mMap[key] = idx;
        return idx;
    }

    static Result<Image> convertImage(const tinygltf::Image& src, int index, bool srgb) {
        std::string name = src.name.empty() ? (src.uri.empty() ? "image" + std::to_string(index) : src.uri) : src.name;
        if (src.image.empty() || src.width <= 0 || src.height <= 0) {
            if (!src.uri.empty() && src.uri.rfind("data:", 0) != 0)
                return makeError("missing image file '" + src.uri + "' (image " + std::to_string(index) + ")");
            return makeError("image " + std::to_string(index) + " ('" + name + "') has no decodable data");
        }
        int comps = src.component, bytesPer = src.bits == 16 ? 2 : 1;
        uint64_t need = uint64_t(src.width) * uint64_t(src.height) * uint64_t(comps) * uint64_t(bytesPer);
        if (comps < 1 || comps > 4 || src.image.size() < need)
            return makeError("image " + std::to_string(index) + " ('" + name + "') has inconsistent pixel data");
        Image out;
        out.name = name;
        out.width = src.width;
        out.height = src.height;
        out.srgb = srgb;
        size_t pixels = size_t(src.width) * size_t(src.height);
        out.rgba8.resize(pixels * 4);
        for (size_t i = 0; i < pixels; ++i) {
            uint8_t c[4] = {0, 0, 0, 255};
            for (int k = 0; k < comps; ++k)  // 16-bit: little-endian, keep the high byte
                c[k] = src.image[(i * size_t(comps) + size_t(k)) * size_t(bytesPer) + size_t(bytesPer - 1)];
            if (comps == 1 || comps == 2) {  // grey (+alpha)
                uint8_t a = comps == 2 ? c[1] : 255;
                c[1] = c[2] = c[0];
                c[3] = a;
            }
            std::memcpy(&out.rgba8[i * 4], c, 4);
        }
        return out;
    }

    const tinygltf::Model& mModel;
    SceneData& mScene;
    std::map<std::pair<int, bool>, int> mMap;
};

// Reads one primitive's attributes and indices (all validated) into the scene's pools.
class PrimitiveConverter {
public:
    PrimitiveConverter(const tinygltf::Model& model, SceneData& scene) : mModel(model), mScene(scene) {}

    // Appends the primitive; returns false (with a warning) when it is skipped.
    Result<bool> convert(const tinygltf::Primitive& p, const std::string& what, int material) {
        if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) {
            mScene.warnings.push_back(what + ": mode " + std::to_string(p.mode) + " is not TRIANGLES, skipped");
            return false;
        }
        auto attr = [&](const char* name) { auto it = p.attributes.find(name); return it == p.attributes.end() ? -1 : it->second; };
        int posIdx = attr("POSITION");
        if (posIdx < 0) {
            mScene.warnings.push_back(what + ": no POSITION attribute, skipped");
            return false;
        }
        Result<AccessorView> pos = viewAccessor(mModel, posIdx, what + " POSITION", 3);
        if (!pos) return makeError(pos.error());
        if (!pos->data && pos->count) return makeError(what + ": the POSITION accessor has no bufferView");
        AccessorView nrm, uv, tan;
        struct Optional { const char* name; int components; AccessorView* out; };
        for (const Optional& o : {Optional{"NORMAL", 3, &nrm}, Optional{"TEXCOORD_0", 2, &uv}, Optional{"TANGENT", 4, &tan}}) {
            const char* name = o.name;
            int want = o.components;
            AccessorView* out = o.out;
            int idx = attr(name);
            if (idx < 0) continue;
            Result<AccessorView> v = viewAccessor(mModel, idx, what + " " + name, want);
            if (!v) return makeError(v.error());
            if (v->count != pos->count)
                return makeError(what + ": " + name + " has " + str(v->count) + " elements but POSITION has " +
                                 str(pos->count));
            *out = *v;
            out->count = v->count ? v->count : 1;  // mark as present
        }
        Result<std::vector<uint32_t>> indices = readIndices(p, what, pos->count);
        if (!indices) return makeError(indices.error());
        if (indices->size() % 3 != 0) {
            mScene.warnings.push_back(what + ": " + str(indices->size()) + " indices is not a multiple of 3; the rest is ignored");
            indices->resize(indices->size() / 3 * 3);
        }
        if (indices->empty() || pos->count == 0) {
            mScene.warnings.push_back(what + ": no triangles, skipped");
            return false;
        }
        if (mScene.vertices.size() + pos->count > GLTF_MAX_ELEMENTS ||
            mScene.indices.size() + indices->size() > GLTF_MAX_ELEMENTS)
            return makeError("the model has more than " + str(GLTF_MAX_ELEMENTS) + " vertices or indices");
        std::vector<Vertex> verts(pos->count);
        for (size_t i = 0; i < verts.size(); ++i) {
            verts[i].position = glm::vec3(readElement(*pos, i));
            if (!std::isfinite(verts[i].position.x) || !std::isfinite(verts[i].position.y) || !std::isfinite(verts[i].position.z))
                return makeError(what + ": POSITION element " + str(i) + " is not finite (" + std::to_string(verts[i].position.x) +
                                 ", " + std::to_string(verts[i].position.y) + ", " + std::to_string(verts[i].position.z) + ")");
            if (nrm.count) verts[i].normal = glm::vec3(readElement(nrm, i));
            if (uv.count) verts[i].uv = glm::vec2(readElement(uv, i));
            if (tan.count) verts[i].tangent = readElement(tan, i);
        }
        append(std::move(verts), std::move(*indices), nrm.count != 0, nrm.count != 0 && tan.count != 0, material);
        return true;
    }

private:
    Result<std::vector<uint32_t>> readIndices(const tinygltf::Primitive& p, const std::string& what, size_t vertexCount) {
        std::vector<uint32_t> out;
        if (p.indices < 0) {
            out.resize(vertexCount);
            std::iota(out.begin(), out.end(), 0u);
            return out;
        }
        Result<AccessorView> v = viewAccessor(mModel, p.indices, what + " indices", 1);
        if (!v) return makeError(v.error());
        int ct = v->componentType;
        if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            return makeError(what + ": indices have component type " + std::to_string(ct) +
                             " (must be unsigned byte, short or int)");
        if (!v->data && v->count) return makeError(what + ": the index accessor has no bufferView");
        out.resize(v->count);
        for (size_t i = 0; i < out.size(); ++i) {
            out[i] = readIndex(*v, i);
            if (out[i] >= vertexCount)
                return makeError(what + ": index " + str(out[i]) + " (at " + str(i) + ") >= vertex count " +
                                 str(vertexCount));
        }
        return out;
    }

    void append(std::vector<Vertex> verts, std::vector<uint32_t> idx, bool hasNormals, bool hasTangents, int material) {
        if (!hasNormals) {  // flat normals (glTF: "client implementations MUST calculate flat normals")
            std::vector<Vertex> flat;
            flat.reserve(idx.size());
            for (size_t t = 0; t < idx.size(); t += 3) {
                Vertex a = verts[idx[t]], b = verts[idx[t + 1]], c = verts[idx[t + 2]];
                glm::vec3 n = glm::cross(b.position - a.position, c.position - a.position);
                float len = glm::length(n);
                n = len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0, 1, 0);
                for (Vertex* v : {&a, &b, &c}) {
                    v->normal = n;
                    flat.push_back(*v);
                }
            }
            verts.swap(flat);
            std::iota(idx.begin(), idx.end(), 0u);
        }
        for (Vertex& v : verts) {
            float len = glm::length(v.normal);
            v.normal = len > 1e-20f && std::isfinite(len) ? v.normal / len : glm::vec3(0, 1, 0);
        }
        if (!hasTangents) generateTangents(verts, idx);
        Primitive prim;
        prim.firstIndex = uint32_t(mScene.indices.size());
        prim.indexCount = uint32_t(idx.size());
        prim.baseVertex = int32_t(mScene.vertices.size());
        prim.vertexCount = uint32_t(verts.size());
        prim.material = material;
        for (const Vertex& v : verts) prim.localBounds.extend(v.position);
        mScene.vertices.insert(mScene.vertices.end(), verts.begin(), verts.end());
        mScene.indices.insert(mScene.indices.end(), idx.begin(), idx.end());
        mScene.primitives.push_back(prim);
    }

    const tinygltf::Model& mModel;
    SceneData& mScene;
};

// World transforms of every mesh, in order of first use, following the node hierarchy.
struct MeshUse {
    std::vector<int> order;                       // mesh indices in order of first use
    std::map<int, std::vector<glm::mat4>> transforms;
    size_t visits = 0, instances = 0;
};

Result<bool> visitNode(const tinygltf::Model& m, int node, const glm::mat4& parent, std::vector<char>& onPath,
                       int depth, MeshUse& use, SceneData& scene) {
    if (node < 0 || size_t(node) >= m.nodes.size())
        return makeError("node " + std::to_string(node) + " does not exist (the file has " + str(m.nodes.size()) + " nodes)");
    if (onPath[size_t(node)] || depth > MAX_NODE_DEPTH)
        return makeError("the node hierarchy has a cycle or is deeper than " + std::to_string(MAX_NODE_DEPTH) +
                         " (at node " + std::to_string(node) + ")");
    if (++use.visits > MAX_NODE_VISITS)
        return makeError("the node hierarchy expands to more than " + str(MAX_NODE_VISITS) +
                         " node visits (nodes listed as children of several parents, at node " + std::to_string(node) + ")");
    const tinygltf::Node& n = m.nodes[size_t(node)];
    glm::mat4 world = parent * nodeMatrix(n);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(world[c][r]))
                return makeError("node " + std::to_string(node) + ": its world transform is not finite (its matrix, TRS or a parent's overflows)");
    if (n.mesh >= 0) {
        if (++use.instances > MAX_MESH_INSTANCES)
            return makeError("the node hierarchy places more than " + str(MAX_MESH_INSTANCES) +
                             " mesh instances (at node " + std::to_string(node) + ")");
        if (size_t(n.mesh) >= m.meshes.size())
            return makeError("node " + std::to_string(node) + " uses mesh " + std::to_string(n.mesh) +
                             ", but the file has " + str(m.meshes.size()));
        if (glm::determinant(glm::mat3(world)) < 0.0f)
            scene.warnings.push_back("node " + std::to_string(node) + " mirrors its mesh; front faces are inverted");
        auto [it, inserted] = use.transforms.try_emplace(n.mesh);
        if (inserted) use.order.push_back(n.mesh);
        it->second.push_back(world);
    }
    onPath[size_t(node)] = 1;
    for (int child : n.children) {
        Result<bool> r = visitNode(m, child, world, onPath, depth + 1, use, scene);
        if (!r) return r;
    }
    onPath[size_t(node)] = 0;
    return true;
}

std::vector<int> rootNodes(const tinygltf::Model& m) {
    if (!m.scenes.empty()) {
        size_t s = m.defaultScene >= 0 && size_t(m.defaultScene) < m.scenes.size() ? size_t(m.defaultScene) : 0;
        return m.scenes[s].nodes;
    }
    std::vector<char> isChild(m.nodes.size(), 0);
    for (const tinygltf::Node& n : m.nodes)
        for (int c : n.children)
            if (c >= 0 && size_t(c) < m.nodes.size()) isChild[size_t(c)] = 1;
    std::vector<int> roots;
    for (size_t i = 0; i < m.nodes.size(); ++i)
        if (!isChild[i]) roots.push_back(int(i));
    return roots;
}

}  // namespace

Result<SceneData> convertGltfModel(const tinygltf::Model& model) {
    // A required extension changes what the data means (Draco-compressed buffers, quantized or
    // transformed attributes); the spec says a loader that lacks it must not load the file.
    if (!model.extensionsRequired.empty())
        return makeError("the file requires the glTF extension '" + model.extensionsRequired.front() +
                         "' (extensionsRequired), which tilelab does not implement");
    SceneData scene;
    MaterialConverter materials(model, scene);
    if (Result<bool> r = materials.convertAll(); !r) return makeError(r.error());
    int defaultMaterial = -1;

    MeshUse use;
    std::vector<char> onPath(model.nodes.size(), 0);
    for (int root : rootNodes(model))
        if (Result<bool> r = visitNode(model, root, glm::mat4(1.0f), onPath, 0, use, scene); !r) return makeError(r.error());

    PrimitiveConverter prims(model, scene);
    for (int meshIndex : use.order) {
        const tinygltf::Mesh& mesh = model.meshes[size_t(meshIndex)];
        const std::vector<glm::mat4>& transforms = use.transforms[meshIndex];
        uint32_t firstInstance = uint32_t(scene.instances.size());
        scene.instances.insert(scene.instances.end(), transforms.begin(), transforms.end());
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const tinygltf::Primitive& prim = mesh.primitives[p];
            int material = prim.material;
            if (material < 0 || size_t(material) >= scene.materials.size()) {
                if (material >= 0)
                    scene.warnings.push_back("mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(p) +
                                             ": material " + std::to_string(material) + " does not exist, default used");
                if (defaultMaterial < 0) {
                    scene.materials.push_back(Material{"default"});
                    defaultMaterial = int(scene.materials.size() - 1);
                }
                material = defaultMaterial;
            }
            std::string what = "mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(p);
            Result<bool> added = prims.convert(prim, what, material);
            if (!added) return makeError(added.error());
            if (*added) addBatchShared(scene, uint32_t(scene.primitives.size() - 1), firstInstance, uint32_t(transforms.size()));
        }
    }
    if (defaultMaterial >= 0 && std::none_of(scene.primitives.begin(), scene.primitives.end(),
                                             [&](const Primitive& p) { return p.material == defaultMaterial; }))
        scene.materials.pop_back();  // only skipped primitives wanted it (it is the last material)
    if (scene.batches.empty()) return makeError("no triangles to draw (no mesh with TRIANGLES primitives in the scene)");
    computeSceneBounds(scene);
    const glm::vec3 size = scene.bounds.size();
    const float extent = std::max({size.x, size.y, size.z});
    auto num = [](float v) { char b[32]; std::snprintf(b, sizeof b, "%g", double(v)); return std::string(b); };
    if (!std::isfinite(extent) || extent > MAX_SCENE_EXTENT)
        return makeError("the scene is " + num(extent) + " units across (x " + num(scene.bounds.min.x) + " .. " +
                         num(scene.bounds.max.x) + "): a vertex or node transform is out of range (at most " +
                         num(MAX_SCENE_EXTENT) + ")");
    if (!(extent > 0.0f))
        return makeError("the scene has no extent (every vertex at one point: a zero scale?)");
    return scene;
}

}  // namespace tl
