// Tests of shaders/shared/light_bounds.h (compiled as C++) and ScreenBounds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "BinningTestUtil.h"
#include "CpuBinner.h"
#include "ScreenBounds.h"
#include "SphereSoa.h"
#include "light_bounds.h"

using namespace tl::binning;
namespace gpu = tl::gpu;

namespace {

const TileGrid GRID = TileGrid::make(1000, 563, 16);
const glm::vec2 VP(1000.0f, 563.0f);

glm::vec2 projectToPixels(const glm::mat4& proj, const glm::vec3& p)
{
    const glm::vec4 c = proj * glm::vec4(p, 1.0f);
    return {(c.x / c.w * 0.5f + 0.5f) * VP.x, (c.y / c.w * 0.5f + 0.5f) * VP.y};
}

// Bounding box of dense samples of the near-clipped sphere's boundary: surface points with
// d >= near, plus the circle where it meets the near plane. Unclipped to the viewport.
glm::vec4 sampledBounds(const glm::vec3& c, float r, const glm::mat4& proj, float nearZ, int n = 40000)
{
    glm::vec4 box(1e30f, 1e30f, -1e30f, -1e30f);
    auto add = [&](const glm::vec3& p) {
        const glm::vec2 q = projectToPixels(proj, p);
        box = glm::vec4(glm::min(glm::vec2(box), q), glm::max(glm::vec2(box.z, box.w), q));
    };
    const float golden = 3.14159265f * (3.0f - std::sqrt(5.0f));
    for (int i = 0; i < n; ++i) {
        const float y = 1.0f - 2.0f * (float(i) + 0.5f) / float(n);
        const float rad = std::sqrt(1.0f - y * y);
        const glm::vec3 p = c + r * glm::vec3(std::cos(golden * i) * rad, y, std::sin(golden * i) * rad);
        if (-p.z >= nearZ) add(p);
    }
    const float h = -nearZ - c.z;  // near plane z = -near, offset from centre
    if (std::abs(h) < r) {
        const float rho = std::sqrt(r * r - h * h);
        for (int i = 0; i < 4096; ++i) {
            const float a = 6.2831853f * float(i) / 4096.0f;
            add(glm::vec3(c.x + rho * std::cos(a), c.y + rho * std::sin(a), -nearZ));
        }
    }
    return box;
}

}  // namespace

TEST(LightBounds, NearFarFromProjection)
{
    const glm::vec2 nf = gpu::tl_projNearFar(glm::perspective(1.0f, 1.7f, 0.25f, 345.0f));
    EXPECT_NEAR(nf.x, 0.25f, 1e-5f);
    EXPECT_NEAR(nf.y, 345.0f, 0.05f);
}

TEST(LightBounds, SphereRectMatchesDenseSamples)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const float nearZ = 0.1f;
    const glm::mat4 proj = test::makeProj(60.0f, GRID, nearZ);
    int checked = 0, clippedByNear = 0;
    for (int i = 0; i < 400; ++i) {
        const glm::vec3 c(u(rng) * 10.0f, u(rng) * 6.0f, -1.0f - (u(rng) + 1.0f) * 10.0f);
        const float r = 0.1f + (u(rng) + 1.0f) * 2.5f;
        const glm::vec4 rect = gpu::tl_boundsSphere(c, r, proj, VP);
        const glm::vec4 s = gpu::tl_clipRectToViewport(sampledBounds(c, r, proj, nearZ), VP);
        if (gpu::tl_rectIsEmpty(s)) continue;  // nothing of it on screen
        ASSERT_FALSE(gpu::tl_rectIsEmpty(rect)) << "sphere " << i;
        ++checked;
        clippedByNear += (-c.z - r < nearZ);
        // Contains every sample, and is tight (sampling misses < 1 px of the true extreme).
        EXPECT_LE(rect.x, s.x + 1e-2f);
        EXPECT_LE(rect.y, s.y + 1e-2f);
        EXPECT_GE(rect.z, s.z - 1e-2f);
        EXPECT_GE(rect.w, s.w - 1e-2f);
        EXPECT_GE(rect.x, s.x - 1.0f);
        EXPECT_GE(rect.y, s.y - 1.0f);
        EXPECT_LE(rect.z, s.z + 1.0f);
        EXPECT_LE(rect.w, s.w + 1.0f);
    }
    EXPECT_GT(checked, 300);
    EXPECT_GT(clippedByNear, 5);
}

TEST(LightBounds, SphereEmptyCasesAndCameraInside)
{
    const glm::mat4 proj = test::makeProj(60.0f, GRID, 0.5f, 100.0f);
    // Behind the camera, between the eye and the near plane, beyond far, off to the side.
    EXPECT_TRUE(gpu::tl_rectIsEmpty(gpu::tl_boundsSphere({0, 0, 5}, 1.0f, proj, VP)));
    EXPECT_TRUE(gpu::tl_rectIsEmpty(gpu::tl_boundsSphere({0, 0, -0.2f}, 0.25f, proj, VP)));
    EXPECT_TRUE(gpu::tl_rectIsEmpty(gpu::tl_boundsSphere({0, 0, -110}, 5.0f, proj, VP)));
    EXPECT_TRUE(gpu::tl_rectIsEmpty(gpu::tl_boundsSphere({100, 0, -10}, 5.0f, proj, VP)));
    // Camera inside the light: full screen. Light crossing the near plane: non-empty.
    const glm::vec4 full = gpu::tl_boundsSphere({0.3f, -0.2f, 0.4f}, 2.0f, proj, VP);
    EXPECT_EQ(full, gpu::tl_fullRect(VP));
    EXPECT_FALSE(gpu::tl_rectIsEmpty(gpu::tl_boundsSphere({0.5f, 0, 0}, 0.8f, proj, VP)));
}

TEST(LightBounds, CornerMethodsNearPlane)
{
    // fov 90: a light whose AABB straddles w = 0 but does not hold the eye.
    const glm::mat4 proj = test::makeProj(90.0f, GRID);
    const glm::vec3 c(1.05f, 0.0f, -0.95f);
    const float r = 1.0f;
    const glm::vec4 exact = gpu::tl_boundsSphere(c, r, proj, VP);
    const glm::vec4 safe = gpu::tl_boundsAabbCorners(c, r, proj, VP);  // view = identity
    const glm::vec4 naive = gpu::tl_boundsNaiveCorners(c, r, proj, VP);
    ASSERT_FALSE(gpu::tl_rectIsEmpty(exact));
    EXPECT_EQ(safe, gpu::tl_fullRect(VP));
    EXPECT_FLOAT_EQ(exact.z, VP.x);  // reaches the right edge ...
    ASSERT_FALSE(gpu::tl_rectIsEmpty(naive));
    EXPECT_LT(naive.z, 0.9f * VP.x);  // ... the naive corners stop well short of it
    // In front of the eye the corner methods agree and contain the exact rect.
    const glm::vec3 c2(1.0f, 0.5f, -8.0f);
    const glm::vec4 e2 = gpu::tl_boundsSphere(c2, 1.5f, proj, VP);
    const glm::vec4 s2 = gpu::tl_boundsAabbCorners(c2, 1.5f, proj, VP);
    EXPECT_EQ(s2, gpu::tl_boundsNaiveCorners(c2, 1.5f, proj, VP));
    EXPECT_LE(s2.x, e2.x);
    EXPECT_LE(s2.y, e2.y);
    EXPECT_GE(s2.z, e2.z);
    EXPECT_GE(s2.w, e2.w);
    EXPECT_GT((s2.z - s2.x) * (s2.w - s2.y), 1.2f * (e2.z - e2.x) * (e2.w - e2.y));
    // Box entirely in front of the near plane: empty.
    EXPECT_TRUE(gpu::tl_rectIsEmpty(gpu::tl_boundsAabbCorners({0, 0, 0.5f}, 0.2f, proj, VP)));
}

TEST(LightBounds, PixelRectToTiles)
{
    const uint32_t s = 16, nx = GRID.tilesX, ny = GRID.tilesY;  // 63 x 36, last column 8 px
    EXPECT_EQ(gpu::tl_pixelRectToTiles({0, 0, 16, 16}, s, nx, ny), glm::ivec4(0, 0, 0, 0));
    EXPECT_EQ(gpu::tl_pixelRectToTiles({15.9f, 0, 16.1f, 16}, s, nx, ny), glm::ivec4(0, 0, 1, 0));
    EXPECT_EQ(gpu::tl_pixelRectToTiles({16, 32, 48, 33}, s, nx, ny), glm::ivec4(1, 2, 2, 2));
    EXPECT_EQ(gpu::tl_pixelRectToTiles({-50, -50, 5000, 5000}, s, nx, ny), glm::ivec4(0, 0, nx - 1, ny - 1));
    EXPECT_EQ(gpu::tl_pixelRectToTiles({990, 560, 1000, 563}, s, nx, ny), glm::ivec4(61, 35, 62, 35));
    const auto empty = [](glm::ivec4 t) { return t.x > t.z || t.y > t.w; };
    EXPECT_TRUE(empty(gpu::tl_pixelRectToTiles(gpu::tl_emptyRect(), s, nx, ny)));
    EXPECT_TRUE(empty(gpu::tl_pixelRectToTiles({-30, 0, -1, 10}, s, nx, ny)));
    EXPECT_TRUE(empty(gpu::tl_pixelRectToTiles({2000, 0, 2100, 10}, s, nx, ny)));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_TRUE(empty(gpu::tl_pixelRectToTiles({nan, 0, 10, 10}, s, nx, ny)));
}

TEST(LightBounds, TileRectsAreRealPixels)
{
    const TileGrid g = TileGrid::make(1000, 563, 7);
    EXPECT_EQ(g.tilesX, 143u);
    EXPECT_EQ(g.tilesY, 81u);
    EXPECT_EQ(g.tilePixelRect(142, 80), glm::vec4(994, 560, 1000, 563));
    EXPECT_EQ(gpu::tl_tilePixelRect(142, 80, 7, VP), g.tilePixelRect(142, 80));
}

TEST(LightBounds, RowSpanContainsSamplesInBand)
{
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const float nearZ = 0.1f;
    const glm::mat4 proj = test::makeProj(70.0f, GRID, nearZ);
    int narrowed = 0;
    for (int i = 0; i < 150; ++i) {
        const glm::vec3 c(u(rng) * 6.0f, u(rng) * 4.0f, -0.5f - (u(rng) + 1.0f) * 6.0f);
        const float r = 0.5f + (u(rng) + 1.0f) * 1.5f;
        const glm::vec4 rect = gpu::tl_boundsSphere(c, r, proj, VP);
        if (gpu::tl_rectIsEmpty(rect)) continue;
        const glm::vec4 ext = gpu::tl_sphereExtremesX(c, r, proj, VP);
        // Sample the clipped ball's volume boundary densely; bucket by 16-px rows.
        std::vector<glm::vec2> spanOfRow(GRID.tilesY, glm::vec2(1e30f, -1e30f));
        const int n = 60000;
        for (int k = 0; k < n; ++k) {
            const float y = 1.0f - 2.0f * (float(k) + 0.5f) / float(n);
            const float rad = std::sqrt(1.0f - y * y), a = 2.39996323f * float(k);
            glm::vec3 p = c + r * glm::vec3(std::cos(a) * rad, y, std::sin(a) * rad);
            if (-p.z < nearZ) continue;
            const glm::vec2 q = projectToPixels(proj, p);
            if (q.y < 0 || q.y >= VP.y) continue;
            glm::vec2& sp = spanOfRow[uint32_t(q.y) / 16];
            sp = glm::vec2(std::min(sp.x, q.x), std::max(sp.y, q.x));
        }
        for (uint32_t row = 0; row < GRID.tilesY; ++row) {
            if (spanOfRow[row].x > spanOfRow[row].y) continue;
            const float y0 = float(row * 16), y1 = std::min(float(row * 16 + 16), VP.y);
            const glm::vec2 s = gpu::tl_sphereRowSpan(ext, gpu::tl_sphereSpanAtPixelY(c, r, proj, VP, y0),
                                                      gpu::tl_sphereSpanAtPixelY(c, r, proj, VP, y1), y0, y1);
            EXPECT_LE(s.x, spanOfRow[row].x + 1e-2f) << "sphere " << i << " row " << row;
            EXPECT_GE(s.y, spanOfRow[row].y - 1e-2f) << "sphere " << i << " row " << row;
            narrowed += (s.y - s.x) < 0.8f * (rect.z - rect.x);
        }
    }
    EXPECT_GT(narrowed, 50);  // the refinement does narrow rows
}

TEST(LightBounds, TileTestAgreesWithPlanes)
{
    const glm::mat4 proj = test::makeProj(60.0f, GRID);
    const glm::vec3 c(0.0f, 0.0f, -10.0f);
    // Centre tile contains the light; a far corner tile does not.
    EXPECT_TRUE(gpu::tl_sphereIntersectsTile(c, 0.5f, proj, VP, GRID.tilesX / 2, GRID.tilesY / 2, 16));
    EXPECT_FALSE(gpu::tl_sphereIntersectsTile(c, 0.5f, proj, VP, 0, 0, 16));
    EXPECT_TRUE(gpu::tl_sphereInFrustum(c, 0.5f, proj));
    EXPECT_FALSE(gpu::tl_sphereInFrustum({0, 0, 3}, 0.5f, proj));
}

TEST(BinningNames, ParseAndPrint)
{
    for (auto m : {BoundsMethod::Sphere, BoundsMethod::AabbCorners, BoundsMethod::NaiveCorners})
        EXPECT_EQ(parseBoundsMethod(toString(m)), m);
    for (auto p : {OverflowPolicy::Drop, OverflowPolicy::Importance, OverflowPolicy::Unbounded})
        EXPECT_EQ(parseOverflowPolicy(toString(p)), p);
    for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) EXPECT_EQ(parseCpuTilerVariant(toString(v)), v);
    EXPECT_EQ(toString(BoundsMethod::AabbCorners), "aabb-corners");
    EXPECT_FALSE(parseBoundsMethod("Sphere").has_value());
    EXPECT_FALSE(parseOverflowPolicy("").has_value());
    EXPECT_EQ(joinNames(boundsMethodNames()), "sphere, aabb-corners, naive-corners");
    EXPECT_EQ(joinNames(overflowPolicyNames()), "drop, importance, unbounded");
    EXPECT_EQ(joinNames(cpuTilerVariantNames()), "thesis, fast");
}

// The fast binner's SIMD sphere bounds (SphereSoa.h, 4 lanes) against the scalar path lane by lane: the same status, the same view centre, and
// for lights fully beyond the near plane the same tiles as clipping and converting the scalar
// pixel rect (tl_clipRectToViewport + tl_pixelRectToTiles), bit for bit. Tile size 1 puts rect
// edges on tile boundaries now and then (the ceil(q) - 1 correction of the vector conversion).
#if defined(TL_SPHERE_AVX512)
// sphereVec16's lanes in sphereVec4's array form.
__attribute__((target("avx512f"), noinline)) static void sphere16ToArrays(const tl::binning::detail::SphereFrame& f,
                                                                           const glm::vec4* l, uint8_t st[16],
                                                                           float c[16][3], int32_t t[16][4],
                                                                           const TileGrid& g)
{
    using namespace tl::binning::detail;
    Sphere16 o;
    sphereVec16(f, l, o, float(g.tileSize), int32_t(g.tilesX), int32_t(g.tilesY));
    for (int k = 0; k < 16; ++k) {
        st[k] = (o.culled >> k & 1u) ? SphereCulled : ((o.general >> k & 1u) ? SphereGeneral : SphereSimple);
        c[k][0] = o.cx[k], c[k][1] = o.cy[k], c[k][2] = o.cz[k];
        t[k][0] = o.tx0[k], t[k][1] = o.ty0[k], t[k][2] = o.tx1[k], t[k][3] = o.ty1[k];
    }
}
#endif

TEST(SphereSoa, VectorLanesEqualScalar)
{
    using namespace tl::binning::detail;
    for (uint32_t tileSize : {1u, 3u, 16u}) {
        const TileGrid g = TileGrid::make(1000, 563, tileSize);
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            test::Scene s = test::randomScene(seed * 131 + tileSize, g, 4096);
            const ViewSetup v = ViewSetup::make(s.view, s.proj, glm::vec2(float(g.width), float(g.height)));
            const glm::vec4 r0 = gpu::tl_projRow(v.proj, 0), r1 = gpu::tl_projRow(v.proj, 1),
                            r2 = gpu::tl_projRow(v.proj, 2), r3 = gpu::tl_projRow(v.proj, 3);
            const glm::vec4 viewPlanes[6] = {r3 + r2, r3 - r2, r3 + r0, r3 - r0, r3 + r1, r3 - r1};
            std::array<glm::vec4, 6> planes;
            for (int i = 0; i < 6; ++i) {
                const glm::vec4 w = viewPlanes[i] * v.view;
                planes[i] = w / glm::length(glm::vec3(w));
            }
            SphereFrame f;
            f.set(planes, v.view, v.proj, v.nearZ, v.viewport.x, v.viewport.y);
            // With 1 px tiles, add lights (found by search) whose rect ends exactly on a pixel
            // boundary inside the viewport: there ceil(q) - 1 != trunc(q).
            if (tileSize == 1) {
                std::mt19937 rng(seed);
                std::uniform_real_distribution<float> u(0.0f, 1.0f);
                size_t found = 0;
                for (int n = 0; n < 4000000 && found < 64; ++n) {
                    const glm::vec4 l = s.lights[size_t(n) % s.lights.size()] *
                                        glm::vec4(1.0f + 0.01f * u(rng), 1.0f + 0.01f * u(rng), 1.0f, 1.0f);
                    glm::vec3 cs;
                    glm::vec4 rect;
                    if (sphereScalar(f, l, cs, rect) != SphereSimple) continue;
                    const bool onX = rect.z > 1.0f && rect.z < v.viewport.x && rect.z == std::floor(rect.z);
                    const bool onY = rect.w > 1.0f && rect.w < v.viewport.y && rect.w == std::floor(rect.w);
                    if (!onX && !onY) continue;
                    s.lights.push_back(l);
                    ++found;
                }
                EXPECT_GT(found, 8u);
            }
            auto check = [&](size_t i, uint8_t st, const float* c, const int32_t* t) {
                glm::vec3 cs;
                glm::vec4 rect;
                const SphereStatus ref = sphereScalar(f, s.lights[i], cs, rect);
                ASSERT_EQ(st, ref) << "light " << i;
                if (ref == SphereCulled) return;
                ASSERT_EQ(glm::vec3(c[0], c[1], c[2]), cs) << "light " << i;
                if (ref != SphereSimple) return;
                const glm::ivec4 tr = gpu::tl_pixelRectToTiles(gpu::tl_clipRectToViewport(rect, v.viewport), g.tileSize,
                                                               g.tilesX, g.tilesY);
                if (tr.x > tr.z) {
                    ASSERT_GT(t[0], t[2]) << "light " << i << " should be off screen";
                    return;
                }
                ASSERT_EQ(glm::ivec4(t[0], t[1], t[2], t[3]), tr) << "light " << i;
            };
            size_t simple = 0;
            for (size_t i = 0; i + 4 <= s.lights.size(); i += 4) {
                uint8_t st[4];
                float c[4][3];
                int32_t t[4][4];
                sphereVec4(f, s.lights.data() + i, st, c, t, float(g.tileSize), int32_t(g.tilesX), int32_t(g.tilesY));
                for (int k = 0; k < 4; ++k) {
                    check(i + k, st[k], c[k], t[k]);
                    simple += st[k] == SphereSimple;
                }
            }
            EXPECT_GT(simple, s.lights.size() / 4);
#if defined(TL_SPHERE_AVX512)
            // The 16-lane path (the fast variant on AVX-512 CPUs), lane for lane the same.
            if (__builtin_cpu_supports("avx512f")) {
                size_t general = 0;
                for (size_t i = 0; i + 16 <= s.lights.size(); i += 16) {
                    uint8_t st[16];
                    float c[16][3];
                    int32_t t[16][4];
                    sphere16ToArrays(f, s.lights.data() + i, st, c, t, g);
                    for (int k = 0; k < 16; ++k) {
                        check(i + k, st[k], c[k], t[k]);
                        general += st[k] == SphereGeneral;
                    }
                }
                EXPECT_GT(general, 0u);   // lanes that reach the near plane occur too
            }
#endif
        }
    }
}

// The fast binner's 4-lane spans on screen lines (SphereSoa.h, lineSpanVec4: row refinement)
// against tl_sphereSpanOnLine lane by lane, bit for bit: random view-space spheres (in front,
// crossing the near plane, holding the eye, behind it) against every tile-row boundary line,
// lines that miss included. A mismatch here would make the fast variant's refined rows differ from
// the thesis loop's.
namespace {
// The lane tests' cases: a 1000 x 563 grid of 16 px tiles, its row boundary lines, and view-space
// spheres of four kinds (0 far, 1 crossing the near plane, 2 around the eye, 3 behind it).
struct LineSpanCases {
    const TileGrid g = TileGrid::make(1000, 563, 16);
    const glm::mat4 proj = test::makeProj(60.0f, g);
    const float nearZ = gpu::tl_projNearFar(proj).x;
    std::vector<glm::vec2> kq;   // (k, q) of every boundary line
    std::mt19937 rng;
    std::uniform_real_distribution<float> u{-1.0f, 1.0f};
    explicit LineSpanCases(uint32_t seed) : rng(seed)
    {
        for (uint32_t j = 0; j <= g.tilesY; ++j)
            kq.push_back(gpu::tl_screenLineSlope(proj, VP, float(std::min(j * g.tileSize, g.height))));
    }
    void sphere(int kind, glm::vec3& c, float& r)
    {
        const float d = kind == 0 ? 2.0f + 40.0f * (u(rng) + 1.0f) : kind == 1 ? nearZ + 0.5f * u(rng)
                      : kind == 2 ? 0.3f * u(rng) : -5.0f - 3.0f * u(rng);
        c = glm::vec3(d * 0.8f * u(rng), d * 0.5f * u(rng), -d);
        r = kind == 2 ? 0.5f + std::abs(u(rng)) : 0.05f + 3.0f * std::abs(u(rng));
    }
};
}  // namespace

#if defined(__SSE2__)
TEST(SphereSoa, LineSpanLanesEqualScalar)
{
    using namespace tl::binning::detail;
    LineSpanCases cs(77);
    const glm::mat4& proj = cs.proj;
    const float nearZ = cs.nearZ;
    size_t nonEmpty = 0, empty = 0, nearCut = 0;
    for (int n = 0; n < 20000; ++n) {
        glm::vec3 c[4];
        float r[4];
        glm::vec2 line[4];
        for (int k = 0; k < 4; ++k) {
            const int kind = (n + k) % 4;
            cs.sphere(kind, c[k], r[k]);
            line[k] = cs.kq[size_t(n * 7 + k) % cs.kq.size()];
            nearCut += kind == 1;
        }
        const V4 cx = {c[0].x, c[1].x, c[2].x, c[3].x}, cy = {c[0].y, c[1].y, c[2].y, c[3].y};
        const V4 cz = {c[0].z, c[1].z, c[2].z, c[3].z}, rv = {r[0], r[1], r[2], r[3]};
        const V4 k = {line[0].x, line[1].x, line[2].x, line[3].x}, q = {line[0].y, line[1].y, line[2].y, line[3].y};
        V4 x0, x1;
        const V4 invQ = {1.0f / q[0], 1.0f / q[1], 1.0f / q[2], 1.0f / q[3]};
        const V4 bMin = {nearZ * q[0], nearZ * q[1], nearZ * q[2], nearZ * q[3]};
        lineSpanVec4(cx, cy, cz, rv, k, q, invQ, bMin, proj[0][0], proj[2][0], VP.x, x0, x1);
        for (int l = 0; l < 4; ++l) {
            const glm::vec2 ref = gpu::tl_sphereSpanOnLine(c[l], r[l], line[l], nearZ, proj, VP);
            const float got[2] = {x0[l], x1[l]};
            ASSERT_EQ(std::memcmp(got, &ref.x, sizeof got), 0)
                << "lane " << l << " c " << c[l].x << " " << c[l].y << " " << c[l].z << " r " << r[l] << ": " << got[0]
                << " " << got[1] << " against " << ref.x << " " << ref.y;
            (ref.x <= ref.y ? nonEmpty : empty) += 1;
        }
    }
    EXPECT_GT(nonEmpty, 5000u);
    EXPECT_GT(empty, 5000u);
    EXPECT_GT(nearCut, 1000u);
}
#endif

#if defined(TL_SPHERE_AVX512)
namespace {
// (a target("avx2") caller, so the always_inline 8-lane function can be inlined into it)
__attribute__((target("avx2"))) void lineSpans8For(const float* cx, const float* cy, const float* cz, const float* r,
                                                   const float* k, const float* q, float nearZ, const glm::mat4& proj,
                                                   float width, float* x0, float* x1)
{
    using namespace tl::binning::detail;
    V8 vcx, vcy, vcz, vr, vk, vq, vi, vb, o0, o1;
    std::memcpy(&vcx, cx, 32), std::memcpy(&vcy, cy, 32), std::memcpy(&vcz, cz, 32), std::memcpy(&vr, r, 32);
    std::memcpy(&vk, k, 32), std::memcpy(&vq, q, 32);
    for (int l = 0; l < 8; ++l) vi[l] = 1.0f / q[l], vb[l] = nearZ * q[l];
    lineSpanVec8(vcx, vcy, vcz, vr, vk, vq, vi, vb, proj[0][0], proj[2][0], width, o0, o1);
    std::memcpy(x0, &o0, 32), std::memcpy(x1, &o1, 32);
}
}  // namespace

// The 8-lane AVX2 twin (refined rows on AVX2 machines), bit for bit against the scalar call on the
// same kinds of spheres and lines.
TEST(SphereSoa, LineSpan8LanesEqualScalar)
{
    if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2 on this CPU";
    LineSpanCases cs(78);
    const glm::mat4& proj = cs.proj;
    const float nearZ = cs.nearZ;
    size_t nonEmpty = 0, empty = 0;
    for (int n = 0; n < 10000; ++n) {
        float cx[8], cy[8], cz[8], r[8], k[8], q[8], x0[8], x1[8];
        for (int l = 0; l < 8; ++l) {
            glm::vec3 c;
            cs.sphere((n + l) % 4, c, r[l]);
            cx[l] = c.x, cy[l] = c.y, cz[l] = c.z;
            const glm::vec2 line = cs.kq[size_t(n * 11 + l) % cs.kq.size()];
            k[l] = line.x, q[l] = line.y;
        }
        lineSpans8For(cx, cy, cz, r, k, q, nearZ, proj, VP.x, x0, x1);
        for (int l = 0; l < 8; ++l) {
            const glm::vec2 ref = gpu::tl_sphereSpanOnLine(glm::vec3(cx[l], cy[l], cz[l]), r[l], glm::vec2(k[l], q[l]), nearZ, proj, VP);
            const float got[2] = {x0[l], x1[l]};
            ASSERT_EQ(std::memcmp(got, &ref.x, sizeof got), 0) << "lane " << l << ": " << got[0] << " " << got[1]
                                                                << " against " << ref.x << " " << ref.y;
            (ref.x <= ref.y ? nonEmpty : empty) += 1;
        }
    }
    EXPECT_GT(nonEmpty, 5000u);
    EXPECT_GT(empty, 5000u);
}
#endif
