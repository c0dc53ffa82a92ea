#include "SceneData.h"

namespace tl {

Aabb Aabb::transformed(const glm::mat4& m) const {
    Aabb out;
    if (!valid()) return out;
    for (int i = 0; i < 8; ++i) {
        glm::vec3 c((i & 1) ? max.x : min.x, (i & 2) ? max.y : min.y, (i & 4) ? max.z : min.z);
        out.extend(glm::vec3(m * glm::vec4(c, 1.0f)));
    }
    return out;
}

uint64_t SceneData::drawnTriangles() const {
    uint64_t n = 0;
    for (const DrawBatch& b : batches) n += uint64_t(primitives[b.primitive].indexCount / 3) * b.instanceCount;
    return n;
}

uint64_t SceneData::instanceCount() const {
    uint64_t n = 0;
    for (const DrawBatch& b : batches) n += b.instanceCount;
    return n;
}

const CameraBookmark* SceneData::bookmark(const std::string& name) const {
    for (const CameraBookmark& b : bookmarks)
        if (b.name == name) return &b;
    return nullptr;
}

}  // namespace tl
