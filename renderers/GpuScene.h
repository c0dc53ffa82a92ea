// GpuScene: a SceneData uploaded to GL — one vertex/index buffer pair, one instance
// buffer, mipmapped textures (sRGB for colour), and per-material GpuDraw records.
// drawBatches() issues the draws of one alpha class with the material bound.
#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "GlUtil.h"
#include "SceneData.h"
#include "gpu_shared.h"

namespace tl {

enum class DrawClass { Opaque, Transparent };  // Opaque includes alpha-masked

class GpuScene {
public:
    explicit GpuScene(const SceneData& scene);
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    // Binds the VAO and, per batch, material textures + draw UBO, then draws.
    // Transparent batches are drawn back to front from eye (sorted by bounds centre).
    void draw(DrawClass cls, const glm::vec3& eye) const;
    bool hasTransparent() const { return !mTransparent.empty(); }
    const Aabb& transparentBounds() const { return mTransparentBounds; }   // world space, of every transparent batch
    // World boxes of the transparent triangles, for where transparent surfaces may show: the
    // triangles binned by centroid into a grid of <= 4096 occupied cells, one box per cell (over
    // 2^22 triangles: one box, transparentBounds()).
    const std::vector<Aabb>& transparentBoxes() const { return mTransparentBoxes; }
    const SceneData& data() const { return *mData; }
    uint64_t gpuBytes() const { return mBytes; }

private:
    struct Batch {
        uint32_t firstIndex, indexCount, firstInstance, instanceCount;
        int32_t baseVertex;
        int material;
        glm::vec3 center;  // world-space centre for sorting
    };
    void drawBatch(const Batch& b) const;
    void transparentPieces(const SceneData& s);

    const SceneData* mData;
    gl::VertexArray mVao;
    gl::Buffer mVertices, mIndices, mInstances, mDraws;
    std::vector<gl::Texture> mTextures;
    gl::Texture mWhite;
    std::vector<Batch> mOpaque, mTransparent;
    Aabb mTransparentBounds;
    std::vector<Aabb> mTransparentBoxes;
    std::vector<GLuint> mMaterialBase, mMaterialNormal;
    std::vector<bool> mMaterialCull;
    uint64_t mBytes = 0;
    size_t mDrawStride = 256;   // GpuDraw records padded to GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT
};

}  // namespace tl
