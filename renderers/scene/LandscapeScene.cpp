// The landscape: a 400 x 400 m heightfield with thousands of instanced rocks, trees and grass.
//
// Everything that depends on the seed (heights, placement, rotations, scales) uses only the
// Rng/mix64 integer hashes, + - * / and sqrt, so a seed gives bit-identical instances on every
// platform (the library is compiled with -ffp-contract=off). The fixed meshes use sin/cos.
#include <algorithm>
#include <cmath>
#include <vector>

#include "MeshBuilder.h"
#include "ProceduralScenes.h"
#include "ProceduralTextures.h"
#include "Random.h"

namespace tl {

namespace {

constexpr float PI = 3.14159265358979323846f;
constexpr float HALF_SIZE = 200.0f;
constexpr int GRID = 256;
constexpr int TREE_COUNT = 700, ROCK_COUNT = 800, GRASS_COUNT = 4000;
const glm::vec2 BENCH_XZ(0.0f, 40.0f);

enum MaterialId { TERRAIN, ROCK, BARK, FOLIAGE, GRASS, MATERIAL_COUNT };

float latticeValue(uint64_t seed, int i, int j) {
    uint64_t h = hashCombine(hashCombine(seed, uint64_t(int64_t(i))), uint64_t(int64_t(j)));
    return float(uint32_t(h >> 40)) * (1.0f / 16777216.0f);
}

float valueNoise(uint64_t seed, float x, float y) {
    float fx = std::floor(x), fy = std::floor(y);
    int ix = int(fx), iy = int(fy);
    float tx = x - fx, ty = y - fy;
    tx = tx * tx * (3.0f - 2.0f * tx);
    ty = ty * ty * (3.0f - 2.0f * ty);
    float a = latticeValue(seed, ix, iy), b = latticeValue(seed, ix + 1, iy);
    float c = latticeValue(seed, ix, iy + 1), d = latticeValue(seed, ix + 1, iy + 1);
    float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
    return top + (bottom - top) * ty;
}

struct Terrain {
    uint64_t seed;
    float height(float x, float z) const {
        float h = 0.0f, amp = 1.0f, freq = 1.0f / 110.0f;
        for (int o = 0; o < 4; ++o) {
            h += amp * (valueNoise(seed + uint64_t(o) * 101, x * freq, z * freq) - 0.5f);
            amp *= 0.45f;
            freq *= 2.1f;
        }
        return 22.0f * h;
    }
    float forest(float x, float z) const { return valueNoise(seed ^ 0xF0E57ull, x / 45.0f, z / 45.0f); }
};

void addMaterials(SceneData& s) {
    s.images.push_back(makeGrassGround("landscape_ground_color", 256));
    s.images.push_back(makeBlockColor("landscape_rock_color", BlockPattern{256, 1, 1, false, 0, 31},
                                      glm::vec3(0.62f, 0.6f, 0.57f), glm::vec3(0.4f)));
    s.images.push_back(makeGrassBlades("landscape_grass_blades", 256));
    s.materials.resize(MATERIAL_COUNT);
    auto mat = [&](int id, const char* name, glm::vec4 c, int tex) {
        s.materials[id].name = name;
        s.materials[id].baseColor = c;
        s.materials[id].baseColorTexture = tex;
        s.materials[id].specular = 0.1f;
    };
    mat(TERRAIN, "terrain", {1, 1, 1, 1}, 0);
    mat(ROCK, "rock", {0.85f, 0.85f, 0.85f, 1}, 1);
    mat(BARK, "bark", {0.33f, 0.22f, 0.13f, 1}, -1);
    mat(FOLIAGE, "foliage", {0.12f, 0.32f, 0.1f, 1}, -1);
    mat(GRASS, "grass", {1, 1, 1, 1}, 2);
    s.materials[GRASS].alphaMode = AlphaMode::Mask;
    s.materials[GRASS].alphaCutoff = 0.5f;
    s.materials[GRASS].doubleSided = true;
}

uint32_t buildTerrain(MeshBuilder& mb, const Terrain& t, float& meanHeight) {
    mb.begin(TERRAIN);
    const float cell = 2.0f * HALF_SIZE / float(GRID);
    double sum = 0.0;
    for (int j = 0; j <= GRID; ++j)
        for (int i = 0; i <= GRID; ++i) {
            float x = -HALF_SIZE + cell * float(i), z = HALF_SIZE - cell * float(j);
            float h = t.height(x, z);
            sum += h;
            glm::vec3 n(t.height(x - cell, z) - t.height(x + cell, z), 2.0f * cell,
                        t.height(x, z - cell) - t.height(x, z + cell));
            mb.vertex({x, h, z}, glm::normalize(n), glm::vec2(x, -z) * 0.25f);
        }
    uint32_t row = GRID + 1;
    for (uint32_t j = 0; j < GRID; ++j)
        for (uint32_t i = 0; i < GRID; ++i) {
            uint32_t a = j * row + i;
            mb.quad(a, a + 1, a + 1 + row, a + row);  // rows go towards -z: counter-clockwise from above
        }
    meanHeight = float(sum / double(row * row));
    return mb.end();
}

// Icosphere (2 subdivisions, 320 triangles) with a few fixed bumps, flattened at the bottom.
uint32_t buildRock(MeshBuilder& mb, uint64_t variant) {
    const float g = 1.6180339887f;
    std::vector<glm::vec3> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                                {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    std::vector<uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2,
                               10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11,
                               6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (glm::vec3& p : v) p = glm::normalize(p);
    for (int level = 0; level < 2; ++level) {
        std::vector<uint32_t> next;
        for (size_t t = 0; t < f.size(); t += 3) {
            uint32_t a = f[t], b = f[t + 1], c = f[t + 2], m[3];
            uint32_t ends[3][2] = {{a, b}, {b, c}, {c, a}};
            for (int e = 0; e < 3; ++e) {  // duplicated midpoints are fine for a rock (smoothed below)
                v.push_back(glm::normalize(v[ends[e][0]] + v[ends[e][1]]));
                m[e] = uint32_t(v.size() - 1);
            }
            next.insert(next.end(), {a, m[0], m[2], b, m[1], m[0], c, m[2], m[1], m[0], m[1], m[2]});
        }
        f.swap(next);
    }
    Rng rng(variant);
    glm::vec3 bumps[5];
    for (glm::vec3& d : bumps) {
        float x = rng.range(-1, 1), y = rng.range(-0.3f, 1), z = rng.range(-1, 1);
        d = glm::normalize(glm::vec3(x, y, z) + glm::vec3(0, 0.01f, 0));
    }
    mb.begin(ROCK);
    for (const glm::vec3& p : v) {
        float r = 1.0f;
        for (const glm::vec3& d : bumps) r += 0.22f * std::pow(std::max(0.0f, glm::dot(p, d)), 3.0f);
        glm::vec3 q = p * r;
        q.y = q.y > 0 ? q.y * 0.7f : q.y * 0.35f;
        mb.vertex(q, p, glm::vec2(q.x + q.y * 0.5f, q.z + q.y * 0.5f) * 0.5f);
    }
    for (size_t t = 0; t < f.size(); t += 3) mb.triangle(f[t], f[t + 1], f[t + 2]);
    return mb.end();
}

// Smooth normals for the current primitive of `mb` (rocks share midpoints only by position).
void smoothPrimitive(SceneData& s, uint32_t prim) {
    Primitive& p = s.primitives[prim];
    std::span<Vertex> verts(s.vertices.data() + p.baseVertex, p.vertexCount);
    std::span<const uint32_t> idx(s.indices.data() + p.firstIndex, p.indexCount);
    // Weld by position first so duplicated midpoints get one normal.
    std::vector<uint32_t> welded(idx.begin(), idx.end());
    for (uint32_t& i : welded)
        for (uint32_t k = 0; k < i; ++k)
            if (verts[k].position == verts[i].position) { i = k; break; }
    generateSmoothNormals(verts, welded);
    for (size_t k = 0; k < idx.size(); ++k) verts[idx[k]].normal = verts[welded[k]].normal;
    generateTangents(verts, idx);
}

uint32_t buildTrunk(MeshBuilder& mb) {
    mb.begin(BARK);
    std::vector<glm::vec2> trunk = {{0.2f, -0.3f}, {0.17f, 0.6f}, {0.14f, 1.4f}, {0.11f, 2.2f}, {0.08f, 2.8f}};
    mb.lathe(glm::vec3(0), trunk, 10, 2.0f);
    return mb.end();
}

uint32_t buildFoliage(MeshBuilder& mb) {
    mb.begin(FOLIAGE);
    for (int i = 0; i < 3; ++i) {
        float r = 1.8f - 0.45f * float(i), y0 = 1.5f + 1.05f * float(i), y1 = y0 + 2.3f - 0.2f * float(i);
        std::vector<glm::vec2> cone = {{0.0f, y0 + 0.25f}, {r, y0}};
        for (int k = 1; k <= 4; ++k) {
            float t = float(k) / 4.0f;
            cone.push_back({r * (1.0f - t), y0 + (y1 - y0) * t});
        }
        mb.lathe(glm::vec3(0), cone, 14, 3.0f);
    }
    return mb.end();
}

// Three crossed, slightly bent blade cards (textured, alpha-masked), 36 triangles.
uint32_t buildGrassTuft(MeshBuilder& mb) {
    mb.begin(GRASS);
    for (int c = 0; c < 3; ++c) {
        float a = PI * float(c) / 3.0f;
        glm::vec3 across(std::cos(a), 0, std::sin(a)), out(-std::sin(a), 0, std::cos(a));
        uint32_t first = mb.vertexCount();
        for (int j = 0; j <= 3; ++j)
            for (int i = 0; i <= 2; ++i) {
                float u = float(i) / 2.0f, v = float(j) / 3.0f;
                glm::vec3 p = across * ((u - 0.5f) * 0.7f) + glm::vec3(0, v * 0.55f, 0) + out * (0.12f * v * v);
                mb.vertex(p, glm::normalize(out * 0.4f + glm::vec3(0, 1, 0)), {u, 1.0f - v});
            }
        for (uint32_t j = 0; j < 3; ++j)
            for (uint32_t i = 0; i < 2; ++i) {
                uint32_t q = first + j * 3 + i;
                mb.quad(q, q + 1, q + 4, q + 3);
            }
    }
    return mb.end();
}

// Rotation about Y from a random unit vector (no trig), then scale, then translation.
glm::mat4 placement(Rng& rng, const glm::vec3& pos, const glm::vec3& scale) {
    float c = 1.0f, s = 0.0f;
    for (int tries = 0; tries < 16; ++tries) {
        float a = rng.range(-1, 1), b = rng.range(-1, 1), r2 = a * a + b * b;
        if (r2 > 0.01f && r2 <= 1.0f) {
            float r = std::sqrt(r2);
            c = a / r;
            s = b / r;
            break;
        }
    }
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(c * scale.x, 0, -s * scale.x, 0);
    m[1] = glm::vec4(0, scale.y, 0, 0);
    m[2] = glm::vec4(s * scale.z, 0, c * scale.z, 0);
    m[3] = glm::vec4(pos, 1);
    return m;
}

glm::vec2 randomXZ(Rng& rng, float half) {
    float x = rng.range(-half, half);
    float z = rng.range(-half, half);
    return {x, z};
}

void placeInstances(SceneData& s, const Terrain& t, uint64_t seed, uint32_t trunk, uint32_t foliage,
                    const uint32_t rocks[2], uint32_t grass) {
    const float edge = HALF_SIZE - 4.0f;
    Rng rng(hashCombine(seed, 0x7EE5));
    std::vector<glm::mat4> trees;
    for (int i = 0; i < TREE_COUNT; ++i) {
        glm::vec2 p = randomXZ(rng, edge);
        for (int tries = 0; tries < 32; ++tries) {  // prefer forest patches, keep the bench view clear
            if (t.forest(p.x, p.y) > 0.5f && glm::length(p - BENCH_XZ) > 18.0f) break;
            p = randomXZ(rng, edge);
        }
        float sc = rng.range(0.7f, 1.5f);
        trees.push_back(placement(rng, {p.x, t.height(p.x, p.y) - 0.1f, p.y}, {sc, sc * rng.range(0.85f, 1.25f), sc}));
    }
    addBatch(s, trunk, trees);
    addBatchShared(s, foliage, s.batches.back().firstInstance, uint32_t(trees.size()));

    Rng rockRng(hashCombine(seed, 0x60C5));
    for (int variant = 0; variant < 2; ++variant) {
        std::vector<glm::mat4> at;
        for (int i = 0; i < ROCK_COUNT / 2; ++i) {
            glm::vec2 p = randomXZ(rockRng, edge);
            float sc = rockRng.range(0.25f, 1.6f);
            glm::vec3 scale;  // one draw per statement: argument evaluation order is unspecified
            scale.x = sc * rockRng.range(0.7f, 1.4f);
            scale.y = sc * rockRng.range(0.6f, 1.1f);
            scale.z = sc * rockRng.range(0.7f, 1.4f);
            at.push_back(placement(rockRng, {p.x, t.height(p.x, p.y) - 0.15f * scale.y, p.y}, scale));
        }
        addBatch(s, rocks[variant], at);
    }

    Rng grassRng(hashCombine(seed, 0x6A55));
    std::vector<glm::mat4> tufts;
    for (int i = 0; i < GRASS_COUNT; ++i) {
        // Half around the bench camera (where it can be seen), half over a 100 m disc.
        float radius = i % 2 ? 100.0f : 30.0f;
        glm::vec2 centre = i % 2 ? glm::vec2(0) : BENCH_XZ + glm::vec2(0, -25.0f), p = centre;
        for (int tries = 0; tries < 16; ++tries) {
            glm::vec2 d = randomXZ(grassRng, 1.0f);
            if (glm::dot(d, d) <= 1.0f) { p = centre + d * radius; break; }
        }
        float sc = grassRng.range(0.7f, 1.4f);
        tufts.push_back(placement(grassRng, {p.x, t.height(p.x, p.y) - 0.03f, p.y}, glm::vec3(sc)));
    }
    addBatch(s, grass, tufts);
}

}  // namespace

SceneData makeLandscape(uint32_t seed) {
    SceneData s;
    s.name = "landscape";
    addMaterials(s);
    Terrain terrain{hashCombine(0x1A4D5CA9Eull, seed)};
    MeshBuilder mb(s);
    float meanHeight = 0.0f;
    std::vector<glm::mat4> identity{glm::mat4(1)};
    addBatch(s, buildTerrain(mb, terrain, meanHeight), identity);
    uint32_t rocks[2] = {buildRock(mb, 0xA0C1), buildRock(mb, 0xB0C2)};
    smoothPrimitive(s, rocks[0]);
    smoothPrimitive(s, rocks[1]);
    uint32_t trunk = buildTrunk(mb), foliage = buildFoliage(mb), grass = buildGrassTuft(mb);
    placeInstances(s, terrain, seed, trunk, foliage, rocks, grass);

    computeSceneBounds(s);
    s.floorY = meanHeight;
    s.nearPlane = 0.1f;
    s.farPlane = 800.0f;
    s.suggestedLightRadius = 6.0f;
    glm::vec3 eye(BENCH_XZ.x, terrain.height(BENCH_XZ.x, BENCH_XZ.y) + 2.0f, BENCH_XZ.y);
    glm::vec3 target(0.0f, terrain.height(0.0f, -80.0f) + 3.0f, -80.0f);
    s.bookmarks.push_back(lookAtBookmark("bench", eye, target));
    s.bookmarks.push_back(lookAtBookmark("overview", {0.0f, s.bounds.max.y + 120.0f, 240.0f}, {0, meanHeight, 0}));
    return s;
}

}  // namespace tl
