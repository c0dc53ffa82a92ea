#include "MeshBuilder.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

namespace tl {

namespace {

constexpr float TWO_PI = 6.28318530717958647692f;
constexpr float SMOOTH_COS = 0.766f;  // cos(40 degrees): lathe joints flatter than this are smooth

glm::vec3 safeNormalize(const glm::vec3& v, const glm::vec3& fallback) {
    float len2 = glm::dot(v, v);
    return len2 > 1e-20f ? v / std::sqrt(len2) : fallback;
}

// Outward normal of a profile segment (dr, dy) in the (radius, height) plane.
glm::vec2 profileNormal(const glm::vec2& a, const glm::vec2& b) {
    glm::vec2 d = b - a;
    glm::vec2 n(d.y, -d.x);
    float len = std::sqrt(glm::dot(n, n));
    return len > 1e-12f ? n / len : glm::vec2(1, 0);
}

}  // namespace

void MeshBuilder::begin(int material) {
    assert(!mOpen);
    mOpen = true;
    mCurrent = Primitive{};
    mCurrent.material = material;
    mCurrent.firstIndex = uint32_t(mScene.indices.size());
    mCurrent.baseVertex = int32_t(mScene.vertices.size());
    mFirstVertex = mScene.vertices.size();
}

uint32_t MeshBuilder::vertex(const glm::vec3& position, const glm::vec3& normal, const glm::vec2& uv) {
    Vertex v;
    v.position = position;
    v.normal = normal;
    v.uv = uv;
    mScene.vertices.push_back(v);
    return uint32_t(mScene.vertices.size() - mFirstVertex - 1);
}

void MeshBuilder::triangle(uint32_t a, uint32_t b, uint32_t c) {
    mScene.indices.push_back(a);
    mScene.indices.push_back(b);
    mScene.indices.push_back(c);
}

void MeshBuilder::quad(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    triangle(a, b, c);
    triangle(a, c, d);
}

void MeshBuilder::quadFacing(uint32_t a, uint32_t b, uint32_t c, uint32_t d, const glm::vec3& facing) {
    glm::vec3 n = glm::cross(position(b) - position(a), position(c) - position(a));
    if (glm::dot(n, facing) >= 0.0f) quad(a, b, c, d);
    else quad(a, d, c, b);
}

const glm::vec3& MeshBuilder::position(uint32_t local) const { return mScene.vertices[mFirstVertex + local].position; }

uint32_t MeshBuilder::vertexCount() const { return uint32_t(mScene.vertices.size() - mFirstVertex); }

uint32_t MeshBuilder::end() {
    assert(mOpen);
    mOpen = false;
    mCurrent.vertexCount = vertexCount();
    mCurrent.indexCount = uint32_t(mScene.indices.size() - mCurrent.firstIndex);
    std::span<Vertex> verts(mScene.vertices.data() + mFirstVertex, mCurrent.vertexCount);
    std::span<const uint32_t> idx(mScene.indices.data() + mCurrent.firstIndex, mCurrent.indexCount);
    generateTangents(verts, idx);
    for (const Vertex& v : verts) mCurrent.localBounds.extend(v.position);
    mScene.primitives.push_back(mCurrent);
    return uint32_t(mScene.primitives.size() - 1);
}

void MeshBuilder::patch(const glm::vec3& origin, const glm::vec3& edgeU, const glm::vec3& edgeV, int nu,
                        int nv, float uvScale) {
    nu = std::max(nu, 1);
    nv = std::max(nv, 1);
    glm::vec3 n = safeNormalize(glm::cross(edgeU, edgeV), glm::vec3(0, 1, 0));
    float lenU = glm::length(edgeU) / uvScale, lenV = glm::length(edgeV) / uvScale;
    uint32_t first = vertexCount();
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i <= nu; ++i) {
            float u = float(i) / float(nu), v = float(j) / float(nv);
            // v grows "down" the texture so the image is upright with edgeV pointing up.
            vertex(origin + u * edgeU + v * edgeV, n, glm::vec2(u * lenU, (1.0f - v) * lenV));
        }
    }
    uint32_t row = uint32_t(nu + 1);
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            uint32_t a = first + uint32_t(j) * row + uint32_t(i);
            quad(a, a + 1, a + 1 + row, a + row);
        }
}

void MeshBuilder::box(const glm::vec3& mn, const glm::vec3& mx, float density, float uvScale) {
    glm::vec3 s = mx - mn;
    auto cells = [&](float len) { return std::max(1, int(std::ceil(len * density))); };
    glm::vec3 X(s.x, 0, 0), Y(0, s.y, 0), Z(0, 0, s.z);
    patch(glm::vec3(mn.x, mn.y, mx.z), X, Y, cells(s.x), cells(s.y), uvScale);            // +Z
    patch(glm::vec3(mx.x, mn.y, mn.z), -X, Y, cells(s.x), cells(s.y), uvScale);           // -Z
    patch(glm::vec3(mx.x, mn.y, mx.z), -Z, Y, cells(s.z), cells(s.y), uvScale);           // +X
    patch(glm::vec3(mn.x, mn.y, mn.z), Z, Y, cells(s.z), cells(s.y), uvScale);            // -X
    patch(glm::vec3(mn.x, mx.y, mx.z), X, -Z, cells(s.x), cells(s.z), uvScale);           // +Y
    patch(glm::vec3(mn.x, mn.y, mn.z), X, Z, cells(s.x), cells(s.z), uvScale);            // -Y
}

void MeshBuilder::lathe(const glm::vec3& base, std::span<const glm::vec2> profile, int segments,
                        float uRepeats) {
    if (profile.size() < 2 || segments < 3) return;
    float arc = 0.0f;
    for (size_t s = 0; s + 1 < profile.size(); ++s) {
        glm::vec2 a = profile[s], b = profile[s + 1];
        float segLen = glm::length(b - a);
        if (segLen < 1e-6f) continue;
        glm::vec2 n = profileNormal(a, b), na = n, nb = n;
        if (s > 0) {
            glm::vec2 np = profileNormal(profile[s - 1], a);
            if (glm::dot(np, n) > SMOOTH_COS) na = glm::normalize(np + n);
        }
        if (s + 2 < profile.size()) {
            glm::vec2 nn = profileNormal(b, profile[s + 2]);
            if (glm::dot(nn, n) > SMOOTH_COS) nb = glm::normalize(nn + n);
        }
        uint32_t first = vertexCount();
        for (int k = 0; k <= segments; ++k) {
            float t = float(k) / float(segments), ang = t * TWO_PI;
            float c = std::cos(ang), sn = std::sin(ang);
            glm::vec3 dir(sn, 0, c);
            vertex(base + glm::vec3(dir.x * a.x, a.y, dir.z * a.x), glm::vec3(dir.x * na.x, na.y, dir.z * na.x),
                   glm::vec2(t * uRepeats, arc));
            vertex(base + glm::vec3(dir.x * b.x, b.y, dir.z * b.x), glm::vec3(dir.x * nb.x, nb.y, dir.z * nb.x),
                   glm::vec2(t * uRepeats, arc + segLen));
        }
        for (int k = 0; k < segments; ++k) {
            uint32_t i0 = first + uint32_t(2 * k);
            quad(i0, i0 + 2, i0 + 3, i0 + 1);
        }
        arc += segLen;
    }
}

void MeshBuilder::surface(int nu, int nv, const std::function<glm::vec3(float, float)>& position,
                          const glm::vec2& uvRepeats) {
    nu = std::max(nu, 1);
    nv = std::max(nv, 1);
    uint32_t first = vertexCount();
    size_t firstGlobal = mScene.vertices.size();
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
            float u = float(i) / float(nu), v = float(j) / float(nv);
            vertex(position(u, v), glm::vec3(0), glm::vec2(u * uvRepeats.x, (1.0f - v) * uvRepeats.y));
        }
    size_t firstIndex = mScene.indices.size();
    uint32_t row = uint32_t(nu + 1);
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            uint32_t a = first + uint32_t(j) * row + uint32_t(i);
            quad(a, a + 1, a + 1 + row, a + row);
        }
    // Normals over this grid only: indices relative to the grid's first vertex.
    std::vector<uint32_t> local(mScene.indices.begin() + std::ptrdiff_t(firstIndex), mScene.indices.end());
    for (uint32_t& i : local) i -= first;
    generateSmoothNormals(std::span<Vertex>(mScene.vertices.data() + firstGlobal, (nu + 1) * (nv + 1)), local);
}

void generateSmoothNormals(std::span<Vertex> vertices, std::span<const uint32_t> indices) {
    std::vector<glm::vec3> acc(vertices.size(), glm::vec3(0));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        uint32_t i0 = indices[t], i1 = indices[t + 1], i2 = indices[t + 2];
        if (i0 >= vertices.size() || i1 >= vertices.size() || i2 >= vertices.size()) continue;
        glm::vec3 n = glm::cross(vertices[i1].position - vertices[i0].position,
                                 vertices[i2].position - vertices[i0].position);  // |n| = 2 * area
        acc[i0] += n;
        acc[i1] += n;
        acc[i2] += n;
    }
    for (size_t i = 0; i < vertices.size(); ++i) vertices[i].normal = safeNormalize(acc[i], glm::vec3(0, 1, 0));
}

glm::vec3 anyPerpendicular(const glm::vec3& n) {
    glm::vec3 other = std::fabs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return safeNormalize(glm::cross(other, n), glm::vec3(1, 0, 0));
}

void generateTangents(std::span<Vertex> vertices, std::span<const uint32_t> indices) {
    std::vector<glm::vec3> tan(vertices.size(), glm::vec3(0)), bit(vertices.size(), glm::vec3(0));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        uint32_t i0 = indices[t], i1 = indices[t + 1], i2 = indices[t + 2];
        if (i0 >= vertices.size() || i1 >= vertices.size() || i2 >= vertices.size()) continue;
        const Vertex &v0 = vertices[i0], &v1 = vertices[i1], &v2 = vertices[i2];
        glm::vec3 e1 = v1.position - v0.position, e2 = v2.position - v0.position;
        glm::vec2 d1 = v1.uv - v0.uv, d2 = v2.uv - v0.uv;
        float det = d1.x * d2.y - d2.x * d1.y;
        if (std::fabs(det) < 1e-12f || !std::isfinite(det)) continue;
        float r = 1.0f / det;
        glm::vec3 sdir = (e1 * d2.y - e2 * d1.y) * r;  // d position / d u
        glm::vec3 tdir = (e2 * d1.x - e1 * d2.x) * r;  // d position / d v
        for (uint32_t i : {i0, i1, i2}) {
            tan[i] += sdir;
            bit[i] += tdir;
        }
    }
    for (size_t i = 0; i < vertices.size(); ++i) {
        glm::vec3 n = vertices[i].normal;
        glm::vec3 t = tan[i] - n * glm::dot(n, tan[i]);  // Gram-Schmidt
        float len2 = glm::dot(t, t);
        if (len2 < 1e-20f || !std::isfinite(len2)) {
            vertices[i].tangent = glm::vec4(anyPerpendicular(n), 1.0f);
            continue;
        }
        t /= std::sqrt(len2);
        float w = glm::dot(glm::cross(n, t), bit[i]) < 0.0f ? -1.0f : 1.0f;
        vertices[i].tangent = glm::vec4(t, w);
    }
}

void addBatch(SceneData& scene, uint32_t primitive, std::span<const glm::mat4> transforms) {
    uint32_t first = uint32_t(scene.instances.size());
    scene.instances.insert(scene.instances.end(), transforms.begin(), transforms.end());
    addBatchShared(scene, primitive, first, uint32_t(transforms.size()));
}

void addBatchShared(SceneData& scene, uint32_t primitive, uint32_t firstInstance, uint32_t count) {
    if (count == 0) return;
    scene.batches.push_back(DrawBatch{primitive, firstInstance, count});
}

void computeSceneBounds(SceneData& scene) {
    scene.bounds = Aabb{};
    for (const DrawBatch& b : scene.batches) {
        const Aabb& local = scene.primitives[b.primitive].localBounds;
        for (uint32_t i = 0; i < b.instanceCount; ++i)
            scene.bounds.extend(local.transformed(scene.instances[b.firstInstance + i]));
    }
}

CameraBookmark lookAtBookmark(const std::string& name, const glm::vec3& eye, const glm::vec3& target,
                              float fovYDeg) {
    glm::vec3 f = safeNormalize(target - eye, glm::vec3(0, 0, -1));
    CameraBookmark b;
    b.name = name;
    b.position = eye;
    b.pitchDeg = glm::degrees(std::asin(std::clamp(f.y, -1.0f, 1.0f)));
    b.yawDeg = glm::degrees(std::atan2(f.x, -f.z));
    b.fovYDeg = fovYDeg;
    return b;
}

}  // namespace tl
