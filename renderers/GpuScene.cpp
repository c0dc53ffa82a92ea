#include "GpuScene.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tl {

using namespace gpu;

GpuScene::GpuScene(const SceneData& s) : mData(&s) {
    gl::DebugGroup g("upload scene");
    mVertices = gl::makeBuffer("scene vertices", s.vertices.size() * sizeof(Vertex), s.vertices.data(), 0);
    mIndices = gl::makeBuffer("scene indices", s.indices.size() * 4, s.indices.data(), 0);
    mInstances = gl::makeBuffer("scene instances", s.instances.size() * sizeof(glm::mat4), s.instances.data(), 0);
    mBytes = s.vertices.size() * sizeof(Vertex) + s.indices.size() * 4 + s.instances.size() * 64;

    mVao = gl::makeVertexArray("scene VAO");
    GLuint vao = mVao.id();
    glVertexArrayVertexBuffer(vao, 0, mVertices.id(), 0, sizeof(Vertex));
    glVertexArrayVertexBuffer(vao, 1, mInstances.id(), 0, sizeof(glm::mat4));
    glVertexArrayBindingDivisor(vao, 1, 1);
    glVertexArrayElementBuffer(vao, mIndices.id());
    auto attr = [&](GLuint loc, GLint n, GLuint off, GLuint binding) {
        glEnableVertexArrayAttrib(vao, loc);
        glVertexArrayAttribFormat(vao, loc, n, GL_FLOAT, GL_FALSE, off);
        glVertexArrayAttribBinding(vao, loc, binding);
    };
    attr(0, 3, offsetof(Vertex, position), 0);
    attr(1, 3, offsetof(Vertex, normal), 0);
    attr(2, 2, offsetof(Vertex, uv), 0);
    attr(3, 4, offsetof(Vertex, tangent), 0);
    for (GLuint c = 0; c < 4; ++c) attr(4 + c, 4, c * 16, 1);

    // Textures: immutable, full mip chain, sRGB for colour data.
    for (size_t i = 0; i < s.images.size(); ++i) {
        const Image& im = s.images[i];
        gl::Texture t = gl::makeTexture(GL_TEXTURE_2D, "image " + std::to_string(i) + " " + im.name);
        int levels = 1 + int(std::floor(std::log2(float(std::max(std::max(im.width, im.height), 1)))));
        glTextureStorage2D(t.id(), levels, im.srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, im.width, im.height);
        // Our images are top row first; glTF UVs have v=0 at the top, which is exactly what
        // uploading top-row-first into GL's "row 0" gives. No flip.
        glTextureSubImage2D(t.id(), 0, 0, 0, im.width, im.height, GL_RGBA, GL_UNSIGNED_BYTE, im.rgba8.data());
        glGenerateTextureMipmap(t.id());
        glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(t.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTextureParameteri(t.id(), GL_TEXTURE_WRAP_T, GL_REPEAT);
        glTextureParameterf(t.id(), GL_TEXTURE_MAX_ANISOTROPY, 8.0f);
        mBytes += uint64_t(im.width) * im.height * 4 * 4 / 3;
        mTextures.push_back(std::move(t));
    }
    mWhite = gl::makeTexture(GL_TEXTURE_2D, "white 1x1");
    glTextureStorage2D(mWhite.id(), 1, GL_RGBA8, 1, 1);
    const uint8_t white[4] = {255, 255, 255, 255};
    glTextureSubImage2D(mWhite.id(), 0, 0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, white);

    // Per-material draw records in one UBO, bound by range per draw (256-byte aligned).
    GLint align = 256;
    glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &align);
    size_t stride = (sizeof(GpuDraw) + align - 1) / align * align;
    mDrawStride = stride;
    std::vector<uint8_t> draws(std::max<size_t>(1, s.materials.size()) * stride);
    for (size_t m = 0; m < s.materials.size(); ++m) {
        const Material& mat = s.materials[m];
        GpuDraw d{};
        d.baseColor = mat.baseColor;
        d.material = glm::vec4(mat.specular, mat.shininess, mat.alphaCutoff, mat.normalScale);
        uint32_t f = 0;
        bool hasBase = mat.baseColorTexture >= 0 && mat.baseColorTexture < int(mTextures.size());
        bool hasNormal = mat.normalTexture >= 0 && mat.normalTexture < int(mTextures.size());
        if (hasBase) f |= TL_DRAW_HAS_BASE_TEX;
        if (hasNormal) f |= TL_DRAW_HAS_NORMAL_TEX;
        if (mat.alphaMode == AlphaMode::Mask) f |= TL_DRAW_ALPHA_MASK;
        if (mat.alphaMode == AlphaMode::Blend) f |= TL_DRAW_ALPHA_BLEND;
        d.flags = glm::uvec4(f, 0, 0, 0);
        std::memcpy(draws.data() + m * stride, &d, sizeof d);
        mMaterialBase.push_back(hasBase ? mTextures[mat.baseColorTexture].id() : mWhite.id());
        mMaterialNormal.push_back(hasNormal ? mTextures[mat.normalTexture].id() : mWhite.id());
        mMaterialCull.push_back(!mat.doubleSided);
    }
    mDraws = gl::makeBuffer("material draw records", draws.size(), draws.data(), 0);

    for (const DrawBatch& db : s.batches) {
        const Primitive& p = s.primitives[db.primitive];
        if (p.indexCount == 0 || db.instanceCount == 0) continue;
        Aabb wb;
        bool blend = s.materials[p.material].alphaMode == AlphaMode::Blend;
        for (uint32_t i = 0; i < db.instanceCount; ++i) wb.extend(p.localBounds.transformed(s.instances[db.firstInstance + i]));
        Batch b{p.firstIndex, p.indexCount, db.firstInstance, db.instanceCount, p.baseVertex, p.material, wb.center()};
        (blend ? mTransparent : mOpaque).push_back(b);
        if (blend) mTransparentBounds.extend(wb);
    }
    transparentPieces(s);
    // Opaque: group by material to cut state changes.
    std::stable_sort(mOpaque.begin(), mOpaque.end(), [](const Batch& a, const Batch& b) { return a.material < b.material; });
}

// World boxes of the transparent geometry, for where transparent surfaces may show (tiled-cpu's
// importance): the triangles binned by centroid into a grid over their bounds (32 cells on the
// longest axis, coarser while more than MAX_PIECES cells are occupied), one box per occupied
// cell, the union of its triangles' boxes -- tight around banners and panes whatever the
// triangles' order. Geometry of more than 2^22 triangles: the whole set's box.
void GpuScene::transparentPieces(const SceneData& s) {
    constexpr size_t MAX_PIECES = 4096;
    uint64_t tris = 0;
    for (const Batch& b : mTransparent) tris += uint64_t(b.indexCount / 3) * b.instanceCount;
    if (tris == 0 || !mTransparentBounds.valid()) return;
    if (tris > (1u << 22)) { mTransparentBoxes.assign(1, mTransparentBounds); return; }
    auto forEachTriangle = [&](auto&& fn) {
        for (const Batch& b : mTransparent)
            for (uint32_t i = 0; i < b.instanceCount; ++i) {
                const glm::mat4& m = s.instances[b.firstInstance + i];
                for (uint64_t t = 0; t < b.indexCount / 3; ++t) {
                    Aabb tri;
                    for (int k = 0; k < 3; ++k) {
                        const int64_t v = int64_t(s.indices[b.firstIndex + t * 3 + uint64_t(k)]) + b.baseVertex;
                        if (v >= 0 && uint64_t(v) < s.vertices.size()) tri.extend(glm::vec3(m * glm::vec4(s.vertices[size_t(v)].position, 1.0f)));
                    }
                    if (tri.valid()) fn(tri);
                }
            }
    };
    const glm::vec3 lo = mTransparentBounds.min, size = glm::max(mTransparentBounds.size(), glm::vec3(1e-6f));
    const float longest = std::max({size.x, size.y, size.z});
    for (int res = 32; res >= 1; res /= 2) {
        const glm::ivec3 n = glm::max(glm::ivec3(glm::ceil(size / longest * float(res))), glm::ivec3(1));
        std::vector<Aabb> cells(size_t(n.x) * n.y * n.z);
        size_t used = 0;
        forEachTriangle([&](const Aabb& t) {
            const glm::ivec3 c = glm::clamp(glm::ivec3((t.center() - lo) / size * glm::vec3(n)), glm::ivec3(0), n - 1);
            Aabb& cell = cells[(size_t(c.z) * n.y + c.y) * n.x + c.x];
            used += !cell.valid();
            cell.extend(t);
        });
        if (used > MAX_PIECES && res > 1) continue;
        mTransparentBoxes.clear();
        for (const Aabb& c : cells)
            if (c.valid()) mTransparentBoxes.push_back(c);
        return;
    }
}

void GpuScene::drawBatch(const Batch& b) const {
    glBindBufferRange(GL_UNIFORM_BUFFER, TL_UBO_DRAW, mDraws.id(), GLintptr(size_t(b.material) * mDrawStride), sizeof(GpuDraw));
    GLuint tex[2] = {mMaterialBase[b.material], mMaterialNormal[b.material]};
    glBindTextures(TL_TEX_BASE_COLOR, 2, tex);
    if (mMaterialCull[b.material]) glEnable(GL_CULL_FACE); else glDisable(GL_CULL_FACE);
    glDrawElementsInstancedBaseVertexBaseInstance(GL_TRIANGLES, GLsizei(b.indexCount), GL_UNSIGNED_INT,
                                                  (const void*)(uintptr_t(b.firstIndex) * 4), GLsizei(b.instanceCount),
                                                  b.baseVertex, b.firstInstance);
}

void GpuScene::draw(DrawClass cls, const glm::vec3& eye) const {
    glBindVertexArray(mVao.id());
    if (cls == DrawClass::Opaque) {
        for (const Batch& b : mOpaque) drawBatch(b);
    } else {
        std::vector<const Batch*> order;
        order.reserve(mTransparent.size());
        for (const Batch& b : mTransparent) order.push_back(&b);
        std::sort(order.begin(), order.end(), [&](const Batch* a, const Batch* b) {
            glm::vec3 da = a->center - eye, dbv = b->center - eye;
            return glm::dot(da, da) > glm::dot(dbv, dbv);
        });
        for (const Batch* b : order) drawBatch(*b);
    }
    glEnable(GL_CULL_FACE);
    glBindVertexArray(0);
}

}  // namespace tl
