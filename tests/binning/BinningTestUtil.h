// BinningTestUtil.h: scenes and the brute-force reference for the binning tests.
//
// The reference works in double precision on each tile's exact frustum: the convex polytope
// whose 8 corners are the tile's pixel-rect corners unprojected to the near and far planes
// (partial edge tiles use their real pixels). A light touches a tile when the exact distance
// from its centre to that polytope is below its radius (by a small margin, so that float
// round-off at exact tangency is not called a miss).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "TileGrid.h"

namespace tl::binning::test {

struct Scene {
    glm::mat4 view{1.0f};
    glm::mat4 proj{1.0f};
    std::vector<glm::vec4> lights;  // world xyz, radius
};

inline glm::mat4 makeProj(float fovYDeg, const TileGrid& g, float nearZ = 0.1f, float farZ = 200.0f)
{
    return glm::perspective(glm::radians(fovYDeg), float(g.width) / float(g.height), nearZ, farZ);
}

// Random camera and lights: most around the look-at target, some close to (or around) the eye,
// radii log-uniform 0.2 .. 8 m, a few big ones.
inline Scene randomScene(uint32_t seed, const TileGrid& g, int lightCount = 150)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    Scene s;
    const glm::vec3 eye(u(rng) * 10.0f, 1.0f + u01(rng) * 5.0f, u(rng) * 10.0f);
    const glm::vec3 target = eye + glm::vec3(u(rng) * 20.0f, u(rng) * 5.0f, -20.0f + u(rng) * 10.0f);
    s.view = glm::lookAt(eye, target, glm::vec3(0, 1, 0));
    s.proj = makeProj(40.0f + u01(rng) * 50.0f, g);
    for (int i = 0; i < lightCount; ++i) {
        const float r = 0.2f * std::pow(40.0f, u01(rng));
        glm::vec3 p;
        if (i % 10 == 0) p = eye + glm::vec3(u(rng), u(rng), u(rng)) * 4.0f;  // near / around the eye
        else p = target + glm::vec3(u(rng) * 30.0f, u(rng) * 10.0f, u(rng) * 30.0f);
        s.lights.emplace_back(p, r);
    }
    return s;
}

// ---- Exact tile frusta ----------------------------------------------------------------------
struct TileFrustum {
    std::array<glm::dvec3, 8> corner;  // index = ix + 2 iy + 4 iz (iz 0 = near, 1 = far)
    std::array<glm::dvec4, 6> plane;   // outward normals: n.p + w > 0 outside
};

inline constexpr int FACES[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 2, 6, 4},
                                    {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}};

inline TileFrustum makeTileFrustum(const glm::dmat4& invProj, const glm::dvec4& px, const glm::dvec2& vp)
{
    TileFrustum f;
    for (int i = 0; i < 8; ++i) {
        const double x = ((i & 1) ? px.z : px.x) / vp.x * 2.0 - 1.0;
        const double y = ((i & 2) ? px.w : px.y) / vp.y * 2.0 - 1.0;
        const double z = (i & 4) ? 1.0 : -1.0;
        const glm::dvec4 v = invProj * glm::dvec4(x, y, z, 1.0);
        f.corner[i] = glm::dvec3(v) / v.w;
    }
    glm::dvec3 centroid(0.0);
    for (const auto& c : f.corner) centroid += c / 8.0;
    for (int k = 0; k < 6; ++k) {
        const glm::dvec3 a = f.corner[FACES[k][0]], b = f.corner[FACES[k][1]], c = f.corner[FACES[k][3]];
        glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
        if (glm::dot(n, centroid - a) > 0.0) n = -n;
        f.plane[k] = glm::dvec4(n, -glm::dot(n, a));
    }
    return f;
}

inline double segmentDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b)
{
    const glm::dvec3 ab = b - a;
    const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return glm::length(p - (a + t * ab));
}

// Exact Euclidean distance from p to the frustum polytope (0 inside).
inline double distanceToFrustum(const TileFrustum& f, const glm::dvec3& p)
{
    bool inside = true;
    for (const auto& pl : f.plane) inside = inside && glm::dot(glm::dvec3(pl), p) + pl.w <= 0.0;
    if (inside) return 0.0;
    double best = 1e300;
    for (int k = 0; k < 6; ++k) {
        const glm::dvec3 n(f.plane[k]);
        const double sd = glm::dot(n, p) + f.plane[k].w;
        const glm::dvec3 q = p - sd * n;
        glm::dvec3 fc(0.0);
        for (int j = 0; j < 4; ++j) fc += f.corner[FACES[k][j]] / 4.0;
        bool inFace = true;
        for (int j = 0; j < 4; ++j) {
            const glm::dvec3 a = f.corner[FACES[k][j]], b = f.corner[FACES[k][(j + 1) % 4]];
            glm::dvec3 m = glm::cross(n, b - a);
            if (glm::dot(m, fc - a) < 0.0) m = -m;
            if (glm::dot(m, q - a) < 0.0) inFace = false;
        }
        if (inFace) {
            best = std::min(best, std::abs(sd));
        } else {
            for (int j = 0; j < 4; ++j)
                best = std::min(best, segmentDistance(p, f.corner[FACES[k][j]], f.corner[FACES[k][(j + 1) % 4]]));
        }
    }
    return best;
}

struct RefEntry {
    uint32_t light;
    double dist;  // exact distance centre -> tile frustum
};

// Per tile, every light whose sphere is within its radius of the tile's planes (a superset of
// the touching ones), with its exact distance.
struct Reference {
    TileGrid grid;
    std::vector<glm::dvec4> lightsView;   // view xyz, radius
    std::vector<std::vector<RefEntry>> near;

    bool touches(const RefEntry& e) const
    {
        const glm::dvec4& l = lightsView[e.light];
        return e.dist < l.w * (1.0 - 1e-4) - 1e-6 * glm::length(glm::dvec3(l));
    }
};

inline Reference buildReference(const Scene& s, const TileGrid& g)
{
    Reference ref;
    ref.grid = g;
    const glm::dmat4 view(s.view), invProj = glm::inverse(glm::dmat4(s.proj));
    for (const auto& l : s.lights) {
        const glm::dvec4 v = view * glm::dvec4(glm::dvec3(l), 1.0);
        ref.lightsView.emplace_back(glm::dvec3(v), double(l.w));
    }
    ref.near.resize(g.tileCount());
    const glm::dvec2 vp(g.width, g.height);
    for (uint32_t ty = 0; ty < g.tilesY; ++ty) {
        for (uint32_t tx = 0; tx < g.tilesX; ++tx) {
            const TileFrustum f = makeTileFrustum(invProj, glm::dvec4(g.tilePixelRect(tx, ty)), vp);
            auto& list = ref.near[g.index(tx, ty)];
            for (uint32_t i = 0; i < ref.lightsView.size(); ++i) {
                const glm::dvec3 c(ref.lightsView[i]);
                const double r = ref.lightsView[i].w;
                bool out = false;
                for (const auto& pl : f.plane) out = out || glm::dot(glm::dvec3(pl), c) + pl.w > r;
                if (!out) list.push_back({i, distanceToFrustum(f, c)});
            }
        }
    }
    return ref;
}

struct Comparison {
    uint64_t missing = 0;            // touching lights absent from a tile with no drops
    uint64_t missingUncovered = 0;   // absent lights beyond what the tile's dropped count explains
    uint64_t loose = 0;              // listed lights that do not touch the tile
    uint64_t refs = 0;               // touching (light, tile) pairs in the reference
};

inline Comparison compare(const Reference& ref, const TileLists& lists)
{
    Comparison c;
    for (uint32_t t = 0; t < ref.grid.tileCount(); ++t) {
        const auto listed = lists.list(t);
        uint64_t absent = 0;
        for (const RefEntry& e : ref.near[t]) {
            if (!ref.touches(e)) continue;
            ++c.refs;
            if (std::find(listed.begin(), listed.end(), e.light) == listed.end()) ++absent;
        }
        if (lists.dropped[t] == 0) c.missing += absent;
        if (absent > lists.dropped[t]) c.missingUncovered += absent - lists.dropped[t];
        for (uint32_t id : listed) {
            auto it = std::find_if(ref.near[t].begin(), ref.near[t].end(),
                                   [&](const RefEntry& e) { return e.light == id; });
            if (it == ref.near[t].end() || it->dist >= ref.lightsView[id].w) ++c.loose;
        }
    }
    return c;
}

// Same lists in the same order, tile by tile.
inline bool sameLists(const TileLists& a, const TileLists& b)
{
    if (a.count != b.count || a.dropped != b.dropped || a.visibleLights != b.visibleLights) return false;
    for (uint32_t t = 0; t < a.count.size(); ++t) {
        const auto la = a.list(t), lb = b.list(t);
        if (!std::equal(la.begin(), la.end(), lb.begin(), lb.end())) return false;
    }
    return true;
}

// The fast Drop lists are compact: tile after tile in tile order, no gap, nothing past the last
// (what the renderers upload is indices whole).
inline bool compactPacked(const TileLists& l)
{
    uint64_t pos = 0;
    for (uint32_t t = 0; t < l.count.size(); ++t) {
        if (l.offset[t] != pos) return false;
        pos += l.count[t];
    }
    return l.indices.size() == pos;
}

}  // namespace tl::binning::test
