// The atrium: a Sponza-like courtyard built from tessellated columns, arches and slabs.
//
// Layout (metres, Y up): the courtyard floor spans x in [-18, 18], z in [-8, 8]; outer walls
// rise to 14 m. Arcade lines run at z = +-5.5 (10 bays each) and x = +-15.5 (4 bays each),
// two storeys of columns with round arches, a gallery floor with a balustrade between them,
// piers and a roof ring at 14 m leaving the courtyard open to the sky. Banners hang in front
// of the arcades.
#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "MeshBuilder.h"
#include "ProceduralScenes.h"
#include "ProceduralTextures.h"

namespace tl {

namespace {

constexpr float PI = 3.14159265358979323846f;
constexpr float HALF_LENGTH = 18.0f, HALF_WIDTH = 8.0f, HEIGHT = 14.0f, WALL_THICKNESS = 0.5f;
constexpr float ARCADE_X = 15.5f, ARCADE_Z = 5.5f, ARCADE_THICKNESS = 0.6f;
constexpr float SLAB_THICKNESS = 0.3f;
constexpr int LONG_BAYS = 10, END_BAYS = 4;
constexpr int COLUMN_SEGMENTS = 24, ARCH_STEPS = 40;

enum MaterialId { STONE, FLOOR, MARBLE, BANNER_RED, BANNER_BLUE, BANNER_GREEN, MATERIAL_COUNT };

struct Storey {
    float floor;   // top of the floor the columns stand on
    float spring;  // capital top = where the arches spring
    float top;     // top of the spandrels = underside of the slab above
};
constexpr Storey STOREYS[2] = {{0.0f, 3.2f, 4.8f}, {4.8f + SLAB_THICKNESS, 8.0f, 9.6f}};

struct Arcade {
    glm::vec3 start;    // first column centre, at floor level 0
    glm::vec3 along;    // unit direction of the arcade
    glm::vec3 toCourt;  // unit normal pointing into the courtyard
    float length;
    int bays;
};

std::vector<Arcade> arcades() {
    glm::vec3 X(1, 0, 0), Z(0, 0, 1);
    return {
        {glm::vec3(-ARCADE_X, 0, ARCADE_Z), X, -Z, 2 * ARCADE_X, LONG_BAYS},
        {glm::vec3(-ARCADE_X, 0, -ARCADE_Z), X, Z, 2 * ARCADE_X, LONG_BAYS},
        {glm::vec3(ARCADE_X, 0, -ARCADE_Z), Z, -X, 2 * ARCADE_Z, END_BAYS},
        {glm::vec3(-ARCADE_X, 0, -ARCADE_Z), Z, X, 2 * ARCADE_Z, END_BAYS},
    };
}

// Column centres (at y = 0) without duplicating the shared corner columns.
std::vector<glm::vec3> columnPositions() {
    std::vector<glm::vec3> out;
    for (const Arcade& a : arcades()) {
        bool endSide = a.bays == END_BAYS;
        for (int i = endSide ? 1 : 0; i <= (endSide ? a.bays - 1 : a.bays); ++i)
            out.push_back(a.start + a.along * (a.length * float(i) / float(a.bays)));
    }
    return out;
}

Material makeMaterial(const char* name, const glm::vec4& color, int baseTex, int normalTex) {
    Material m;
    m.name = name;
    m.baseColor = color;
    m.baseColorTexture = baseTex;
    m.normalTexture = normalTex;
    return m;
}

void addMaterials(SceneData& s) {
    BlockPattern stone{256, 2, 4, true, 4, 17};
    BlockPattern floor{256, 2, 2, false, 3, 23};
    s.images.push_back(makeBlockColor("atrium_stone_color", stone, glm::vec3(0.86f, 0.8f, 0.7f), glm::vec3(0.55f)));
    s.images.push_back(makeBlockNormal("atrium_stone_normal", stone, 6.0f));
    s.images.push_back(makeBlockColor("atrium_floor_color", floor, glm::vec3(0.62f, 0.58f, 0.52f), glm::vec3(0.3f)));
    s.images.push_back(makeBlockNormal("atrium_floor_normal", floor, 4.0f));
    s.images.push_back(makeClothColor("atrium_cloth_color", 256));
    s.materials.resize(MATERIAL_COUNT);
    s.materials[STONE] = makeMaterial("stone", glm::vec4(0.9f, 0.85f, 0.75f, 1), 0, 1);
    s.materials[FLOOR] = makeMaterial("floor", glm::vec4(0.55f, 0.5f, 0.45f, 1), 2, 3);
    s.materials[MARBLE] = makeMaterial("marble", glm::vec4(0.92f, 0.9f, 0.86f, 1), -1, -1);
    s.materials[MARBLE].specular = 0.5f;
    s.materials[MARBLE].shininess = 64.0f;
    const char* names[3] = {"banner_red", "banner_blue", "banner_green"};
    glm::vec4 colors[3] = {{0.75f, 0.07f, 0.05f, 0.6f}, {0.08f, 0.16f, 0.7f, 0.6f}, {0.08f, 0.55f, 0.12f, 0.6f}};
    for (int i = 0; i < 3; ++i) {
        Material& m = s.materials[BANNER_RED + i];
        m = makeMaterial(names[i], colors[i], 4, -1);
        m.alphaMode = AlphaMode::Blend;
        m.doubleSided = true;
        m.specular = 0.05f;
    }
}

// Column profile (radius, height) for a column of total height h: plinth, torus, tapered shaft
// with entasis, necking ring, flared echinus, square-ish abacus.
std::vector<glm::vec2> columnProfile(float h) {
    std::vector<glm::vec2> p = {{0.42f, 0.0f}, {0.42f, 0.12f}, {0.36f, 0.12f}};
    for (int i = 0; i <= 8; ++i) {  // torus
        float a = -0.5f * PI + PI * float(i) / 8.0f;
        p.push_back({0.30f + 0.07f * std::cos(a), 0.19f + 0.07f * std::sin(a)});
    }
    float shaftBottom = 0.26f, shaftTop = h - 0.42f;
    for (int i = 0; i <= 12; ++i) {  // shaft
        float t = float(i) / 12.0f;
        p.push_back({0.28f - 0.04f * t * t, shaftBottom + (shaftTop - shaftBottom) * t});
    }
    for (int i = 0; i <= 6; ++i) {  // necking ring
        float a = -0.5f * PI + PI * float(i) / 6.0f;
        p.push_back({0.24f + 0.035f * std::cos(a), shaftTop + 0.035f + 0.035f * std::sin(a)});
    }
    for (int i = 0; i <= 6; ++i) {  // echinus
        float t = float(i) / 6.0f;
        p.push_back({0.24f + 0.2f * t * t, shaftTop + 0.07f + 0.23f * t});
    }
    p.insert(p.end(), {{0.46f, h - 0.12f}, {0.46f, h}, {0.0f, h}});
    return p;
}

std::vector<glm::vec2> balusterProfile(float h) {
    std::vector<glm::vec2> p = {{0.07f, 0.0f}, {0.07f, 0.05f}};
    for (int i = 0; i <= 8; ++i) {  // vase shape
        float t = float(i) / 8.0f;
        float bulge = std::sin(PI * std::min(1.0f, t * 1.4f));
        p.push_back({0.035f + 0.045f * bulge, 0.05f + (h - 0.12f) * t});
    }
    p.insert(p.end(), {{0.06f, h - 0.05f}, {0.06f, h}, {0.0f, h}});
    return p;
}

// One arch bay: the intrados (a half-annulus extruded through the arcade) and the front/back
// spandrel faces between the semicircle and the rectangle up to the slab.
void archBay(MeshBuilder& mb, const glm::vec3& centre, const glm::vec3& along, const glm::vec3& toCourt,
             float halfSpan, float innerR, float height) {
    const glm::vec3 up(0, 1, 0);
    const float halfT = ARCADE_THICKNESS * 0.5f, uv = 2.0f;
    auto at = [&](float s, float y, float d) { return centre + along * s + up * y + toCourt * d; };
    const int depthSteps = 4;
    uint32_t first = mb.vertexCount();
    for (int k = 0; k <= ARCH_STEPS; ++k) {
        float th = PI * float(k) / float(ARCH_STEPS), c = std::cos(th), sn = std::sin(th);
        glm::vec3 n = -(along * c + up * sn);
        for (int j = 0; j <= depthSteps; ++j) {
            float d = -halfT + ARCADE_THICKNESS * float(j) / float(depthSteps);
            mb.vertex(at(innerR * c, innerR * sn, d), n, glm::vec2(innerR * th / uv, d / uv));
        }
    }
    for (int k = 0; k < ARCH_STEPS; ++k)
        for (int j = 0; j < depthSteps; ++j) {
            uint32_t a = first + uint32_t(k * (depthSteps + 1) + j), b = a + uint32_t(depthSteps + 1);
            glm::vec3 mid = (mb.position(a) + mb.position(b + 1)) * 0.5f;
            glm::vec3 axis = centre + toCourt * glm::dot(mid - centre, toCourt);  // faces the arch axis
            mb.quadFacing(a, b, b + 1, a + 1, axis - mid);
        }
    // Spandrels: rays from the arch centre, with the rectangle's corners among the angles.
    std::vector<float> angles;
    for (int k = 0; k <= ARCH_STEPS; ++k) angles.push_back(PI * float(k) / float(ARCH_STEPS));
    float corner = std::atan2(height, halfSpan);
    angles.push_back(corner);
    angles.push_back(PI - corner);
    std::sort(angles.begin(), angles.end());
    const int rings = 3;
    for (float side : {1.0f, -1.0f}) {
        glm::vec3 n = toCourt * side;
        uint32_t base = mb.vertexCount();
        for (float th : angles) {
            float c = std::cos(th), sn = std::sin(th);
            float tRect = std::min(std::fabs(c) > 1e-6f ? halfSpan / std::fabs(c) : 1e9f,
                                   sn > 1e-6f ? height / sn : 1e9f);
            for (int r = 0; r <= rings; ++r) {
                float rad = innerR + (tRect - innerR) * float(r) / float(rings);
                float s = rad * c, y = rad * sn;
                mb.vertex(at(s, y, halfT * side), n, glm::vec2((s + halfSpan) / uv, -(y + centre.y) / uv));
            }
        }
        for (size_t k = 0; k + 1 < angles.size(); ++k)
            for (int r = 0; r < rings; ++r) {
                uint32_t a = base + uint32_t(k * (rings + 1) + r), b = a + uint32_t(rings + 1);
                mb.quadFacing(a, a + 1, b + 1, b, n);
            }
    }
}

void buildArcades(MeshBuilder& mb) {
    for (const Arcade& a : arcades()) {
        float span = a.length / float(a.bays), half = span * 0.5f;
        for (const Storey& st : STOREYS)
            for (int i = 0; i < a.bays; ++i) {
                glm::vec3 c = a.start + a.along * (span * (float(i) + 0.5f)) + glm::vec3(0, st.spring, 0);
                archBay(mb, c, a.along, a.toCourt, half, half - 0.3f, st.top - st.spring);
            }
    }
}

void buildShell(MeshBuilder& mb) {
    const float L = HALF_LENGTH, W = HALF_WIDTH, T = WALL_THICKNESS, uv = 2.0f;
    mb.box({-L - T, 0, W}, {L + T, HEIGHT, W + T}, 1.0f, uv);      // long walls
    mb.box({-L - T, 0, -W - T}, {L + T, HEIGHT, -W}, 1.0f, uv);
    mb.box({L, 0, -W}, {L + T, HEIGHT, W}, 1.0f, uv);              // end walls
    mb.box({-L - T, 0, -W}, {-L, HEIGHT, W}, 1.0f, uv);
    const float inZ = ARCADE_Z - ARCADE_THICKNESS * 0.5f, inX = ARCADE_X - ARCADE_THICKNESS * 0.5f;
    for (const Storey& st : STOREYS) {  // gallery floor and terrace slabs over the corridors
        float y0 = st.top, y1 = st.top + SLAB_THICKNESS;
        mb.box({-L, y0, inZ}, {L, y1, W}, 1.0f, uv);
        mb.box({-L, y0, -W}, {L, y1, -inZ}, 1.0f, uv);
        mb.box({inX, y0, -inZ}, {L, y1, inZ}, 1.0f, uv);
        mb.box({-L, y0, -inZ}, {-inX, y1, inZ}, 1.0f, uv);
    }
    // Third level: piers on the column positions, a parapet, and the roof ring with its opening.
    const float terrace = STOREYS[1].top + SLAB_THICKNESS, roof = HEIGHT - 0.35f;
    for (const glm::vec3& p : columnPositions())
        mb.box({p.x - 0.25f, terrace, p.z - 0.25f}, {p.x + 0.25f, roof, p.z + 0.25f}, 2.0f, uv);
    mb.box({-ARCADE_X, terrace, ARCADE_Z - 0.12f}, {ARCADE_X, terrace + 0.9f, ARCADE_Z + 0.12f}, 1.0f, uv);
    mb.box({-ARCADE_X, terrace, -ARCADE_Z - 0.12f}, {ARCADE_X, terrace + 0.9f, -ARCADE_Z + 0.12f}, 1.0f, uv);
    const float openZ = 4.0f, openX = 14.0f;
    mb.box({-L - T, roof, openZ}, {L + T, HEIGHT, W + T}, 1.0f, uv);
    mb.box({-L - T, roof, -W - T}, {L + T, HEIGHT, -openZ}, 1.0f, uv);
    mb.box({openX, roof, -openZ}, {L + T, HEIGHT, openZ}, 1.0f, uv);
    mb.box({-L - T, roof, -openZ}, {-openX, HEIGHT, openZ}, 1.0f, uv);
}

// Balustrade of the upper gallery: plinth and handrail boxes (stone) plus baluster positions.
std::vector<glm::mat4> buildBalustrade(MeshBuilder& mb) {
    std::vector<glm::mat4> balusters;
    const float y0 = STOREYS[1].floor, railY = y0 + 0.95f;
    for (const Arcade& a : arcades()) {
        float span = a.length / float(a.bays);
        glm::vec3 side = glm::cross(glm::vec3(0, 1, 0), a.along) * 0.11f;
        for (int i = 0; i < a.bays; ++i) {
            glm::vec3 p0 = a.start + a.along * (span * float(i) + 0.45f), p1 = p0 + a.along * (span - 0.9f);
            glm::vec3 lo = glm::min(p0, p1) - glm::abs(side), hi = glm::max(p0, p1) + glm::abs(side);
            mb.box({lo.x, y0, lo.z}, {hi.x, y0 + 0.1f, hi.z}, 2.0f, 2.0f);
            mb.box({lo.x, railY, lo.z}, {hi.x, railY + 0.1f, hi.z}, 2.0f, 2.0f);
            int count = std::max(1, int((span - 0.9f) / 0.28f));
            for (int k = 0; k < count; ++k) {
                glm::vec3 p = p0 + a.along * ((span - 0.9f) * (float(k) + 0.5f) / float(count));
                balusters.push_back(glm::translate(glm::mat4(1), glm::vec3(p.x, y0 + 0.1f, p.z)));
            }
        }
    }
    return balusters;
}

struct Banner {
    glm::vec3 topCentre;
    glm::vec3 toCourt;
    float width, length;
    int material;
};

std::vector<Banner> bannerLayout() {
    std::vector<Banner> out;
    const float slabUnder = STOREYS[0].top - 0.05f, inZ = ARCADE_Z - ARCADE_THICKNESS * 0.5f - 0.15f;
    int colour = 0;
    for (float side : {1.0f, -1.0f})
        for (int i = 1; i < LONG_BAYS; i += 2) {
            float x = -ARCADE_X + 2 * ARCADE_X * (float(i) + 0.5f) / float(LONG_BAYS);
            out.push_back({{x, slabUnder, side * inZ}, {0, 0, -side}, 1.9f, 3.3f, BANNER_RED + colour++ % 3});
        }
    const float terraceUnder = STOREYS[1].top - 0.05f, inX = ARCADE_X - ARCADE_THICKNESS * 0.5f - 0.15f;
    for (float side : {1.0f, -1.0f})
        for (float z : {-1.375f, 1.375f})
            out.push_back({{side * inX, terraceUnder, z}, {-side, 0, 0}, 1.8f, 3.6f, BANNER_RED + colour++ % 3});
    return out;
}

void buildBanner(MeshBuilder& mb, const Banner& b, float phase) {
    const glm::vec3 up(0, 1, 0);
    glm::vec3 along = glm::cross(up, b.toCourt);  // along x up = toCourt: front faces the courtyard
    auto pos = [&](float u, float v) {
        float hang = 1.0f - v;  // 0 at the top (fixed), 1 at the bottom
        float wave = 0.07f * std::sin(2.0f * PI * (1.3f * u + 0.6f * v) + phase) * std::sqrt(hang);
        float billow = 0.12f * hang * (1.0f - 4.0f * (u - 0.5f) * (u - 0.5f));
        return b.topCentre + along * ((u - 0.5f) * b.width) - up * (hang * b.length) + b.toCourt * (wave + billow);
    };
    mb.surface(20, 44, pos, glm::vec2(1.0f, 1.0f));
}

void addBookmarks(SceneData& s) {
    // bench: eye height at the west end of the courtyard looking east down its length.
    CameraBookmark bench = lookAtBookmark("bench", {-14.0f, 1.7f, 0.0f}, {18.0f, 2.6f, 0.0f});
    s.bookmarks.push_back(bench);
    s.bookmarks.push_back(lookAtBookmark("overview", {-6.0f, 30.0f, 22.0f}, {0.0f, 1.0f, 0.0f}));
    s.bookmarks.push_back(lookAtBookmark("gallery", {-16.5f, STOREYS[1].floor + 1.7f, 6.7f},
                                         {16.0f, STOREYS[1].floor + 1.2f, 6.2f}));
}

}  // namespace

SceneData makeAtrium() {
    SceneData s;
    s.name = "atrium";
    addMaterials(s);
    MeshBuilder mb(s);
    std::vector<glm::mat4> identity{glm::mat4(1)};

    mb.begin(FLOOR);
    mb.patch({-HALF_LENGTH, 0, HALF_WIDTH}, {2 * HALF_LENGTH, 0, 0}, {0, 0, -2 * HALF_WIDTH}, 72, 32, 2.0f);
    addBatch(s, mb.end(), identity);

    mb.begin(STONE);
    buildShell(mb);
    buildArcades(mb);
    std::vector<glm::mat4> balusters = buildBalustrade(mb);
    addBatch(s, mb.end(), identity);

    for (int storey = 0; storey < 2; ++storey) {
        const Storey& st = STOREYS[storey];
        std::vector<glm::vec2> profile = columnProfile(st.spring - st.floor);
        mb.begin(MARBLE);
        mb.lathe(glm::vec3(0), profile, COLUMN_SEGMENTS, 2.0f);
        uint32_t prim = mb.end();
        std::vector<glm::mat4> at;
        for (const glm::vec3& p : columnPositions()) at.push_back(glm::translate(glm::mat4(1), p + glm::vec3(0, st.floor, 0)));
        addBatch(s, prim, at);
    }
    mb.begin(MARBLE);
    std::vector<glm::vec2> bp = balusterProfile(0.85f);
    mb.lathe(glm::vec3(0), bp, 12, 1.0f);
    addBatch(s, mb.end(), balusters);

    std::vector<Banner> banners = bannerLayout();
    for (int m = BANNER_RED; m <= BANNER_GREEN; ++m) {
        mb.begin(m);
        for (size_t i = 0; i < banners.size(); ++i)
            if (banners[i].material == m) buildBanner(mb, banners[i], float(i) * 1.7f);
        addBatch(s, mb.end(), identity);
    }

    computeSceneBounds(s);
    s.floorY = 0.0f;
    s.nearPlane = 0.1f;
    s.farPlane = 100.0f;
    s.suggestedLightRadius = 2.4f;
    addBookmarks(s);
    return s;
}

}  // namespace tl
