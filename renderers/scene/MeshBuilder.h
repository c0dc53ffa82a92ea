// MeshBuilder: appends primitives (and instanced draw batches) to a SceneData.
//
//   MeshBuilder mb(scene);
//   mb.begin(materialIndex);           // start a primitive
//   mb.patch(...); mb.lathe(...);      // shapes, or vertex()/triangle() directly
//   uint32_t prim = mb.end();          // tangents from UVs, bounds; returns the primitive index
//   addBatch(scene, prim, {transforms});
//
// Indices passed to triangle()/quad() are local to the current primitive (baseVertex is set).
// Front faces are counter-clockwise. The free functions below (normals, tangents, bounds,
// bookmarks) are shared with the glTF loader.
#pragma once
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "SceneData.h"

namespace tl {

class MeshBuilder {
public:
    explicit MeshBuilder(SceneData& scene) : mScene(scene) {}

    void begin(int material);
    uint32_t vertex(const glm::vec3& position, const glm::vec3& normal, const glm::vec2& uv);
    void triangle(uint32_t a, uint32_t b, uint32_t c);
    void quad(uint32_t a, uint32_t b, uint32_t c, uint32_t d);  // counter-clockwise from the front
    // A quad wound so that its front faces along `facing` (either order of a-b-c-d accepted).
    void quadFacing(uint32_t a, uint32_t b, uint32_t c, uint32_t d, const glm::vec3& facing);
    const glm::vec3& position(uint32_t local) const;
    uint32_t vertexCount() const;
    uint32_t end();  // computes tangents and bounds; returns the primitive index

    // A flat rectangle origin + u*edgeU + v*edgeV (u, v in [0,1]) of nu x nv quads. The front
    // faces along cross(edgeU, edgeV). UVs are world lengths divided by uvScale (metres per repeat).
    void patch(const glm::vec3& origin, const glm::vec3& edgeU, const glm::vec3& edgeV, int nu, int nv,
               float uvScale);
    // An axis-aligned box, all six faces outward; each face has about `density` quads per metre.
    void box(const glm::vec3& min, const glm::vec3& max, float density, float uvScale);
    // A surface of revolution around the vertical axis through `base`. profile = (radius, height)
    // from bottom to top; normals are smooth across joints flatter than ~40 degrees, else hard.
    void lathe(const glm::vec3& base, std::span<const glm::vec2> profile, int segments, float uRepeats);
    // A (nu+1) x (nv+1) vertex grid from a position function of (u, v) in [0,1]^2; normals are
    // computed from the surface (area-weighted), front = counter-clockwise in (u, v).
    void surface(int nu, int nv, const std::function<glm::vec3(float, float)>& position,
                 const glm::vec2& uvRepeats);

private:
    SceneData& mScene;
    Primitive mCurrent;
    size_t mFirstVertex = 0;
    bool mOpen = false;
};

// Area-weighted smooth normals for the vertices referenced by `indices` (local to `vertices`).
void generateSmoothNormals(std::span<Vertex> vertices, std::span<const uint32_t> indices);
// Per-vertex tangents from UV derivatives, accumulated per triangle, Gram-Schmidt against the
// normal, w = handedness. Falls back to any perpendicular where UVs are degenerate.
void generateTangents(std::span<Vertex> vertices, std::span<const uint32_t> indices);
// A unit vector perpendicular to n.
glm::vec3 anyPerpendicular(const glm::vec3& n);

// Appends `transforms` to scene.instances and one batch drawing `primitive` with them.
void addBatch(SceneData& scene, uint32_t primitive, std::span<const glm::mat4> transforms);
// A batch reusing instances [firstInstance, firstInstance + count) already in the scene.
void addBatchShared(SceneData& scene, uint32_t primitive, uint32_t firstInstance, uint32_t count);
// scene.bounds = union of every batch's primitive bounds under each of its instances.
void computeSceneBounds(SceneData& scene);
// A bookmark at `eye` looking at `target` (yaw 0 = -Z, yaw 90 = +X, pitch up positive).
CameraBookmark lookAtBookmark(const std::string& name, const glm::vec3& eye, const glm::vec3& target,
                              float fovYDeg = 60.0f);

}  // namespace tl
