// SphereSoa.h: the CPU binner's sphere bounds, scalar and 4, 8 (AVX2) or 16 (AVX-512) lights at a time (internal header of
// CpuBinner.cpp; not part of the GPU-shared light_bounds.h).
//
// Per light: world-space frustum cull (6 unit planes), view transform, and for spheres fully
// beyond the near plane (d - r > near) the closed form of the tangent lines through the eye,
// per axis a = x or y, d = -z (the same extremes tl_discRatioRange finds by tangent points):
//     min/max a/d = (a d -+ r sqrt(a^2 + d^2 - r^2)) / (d^2 - r^2)
// one sqrt per axis and one shared division. Spheres reaching the near plane (or the eye) are
// `General`: the caller falls back to tl_boundsSphereUnculled (exact near clipping).
//
// Scalar and vector code run the very same IEEE operations in the same order (no FMA: the file
// that includes this is compiled with -ffp-contract=off), so both variants of the binner get
// bit-identical rects whichever path a light took.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

namespace tl::binning::detail {

enum SphereStatus : uint8_t { SphereCulled = 0, SphereSimple = 1, SphereGeneral = 2 };

struct SphereFrame {
    float pl[6][4];      // world planes, unit normals, inside when n.p + w >= 0
    float vm[4][3];      // view matrix columns 0..3, rows 0..2 (c = vm0 x + vm1 y + vm2 z + vm3)
    float nearZ;
    float p00, p20, p11, p21;  // proj entries for ratio -> pixel
    float width, height;

    void set(const std::array<glm::vec4, 6>& planes, const glm::mat4& view, const glm::mat4& proj,
             float nearPlane, float w, float h)
    {
        for (int i = 0; i < 6; ++i)
            for (int k = 0; k < 4; ++k) pl[i][k] = planes[i][k];
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 3; ++r) vm[c][r] = view[c][r];
        nearZ = nearPlane;
        p00 = proj[0][0];
        p20 = proj[2][0];
        p11 = proj[1][1];
        p21 = proj[2][1];
        width = w;
        height = h;
    }
};

// Ops written once as a template so that T = float and T = 4- or 16-lane vector do the same
// thing: cull() up to the two square roots' arguments, rect() from the roots on (split so that
// the 16-lane caller, an AVX-512 target function, can take the roots itself).
template <class T, class M> struct SphereMath {
    static inline void cull(const SphereFrame& f, const T& x, const T& y, const T& z, const T& r, M& culled,
                            M& simple, T& cx, T& cy, T& cz, T& d, T& inv, T& sx2, T& sy2)
    {
        const T negR = T{} - r;
        culled = M{};
        for (int i = 0; i < 6; ++i) {
            const T dist = T{} + f.pl[i][0] * x + f.pl[i][1] * y + f.pl[i][2] * z + f.pl[i][3];
            culled = culled | M(dist < negR);
        }
        cx = T{} + f.vm[0][0] * x + f.vm[1][0] * y + f.vm[2][0] * z + f.vm[3][0];
        cy = T{} + f.vm[0][1] * x + f.vm[1][1] * y + f.vm[2][1] * z + f.vm[3][1];
        cz = T{} + f.vm[0][2] * x + f.vm[1][2] * y + f.vm[2][2] * z + f.vm[3][2];
        d = T{} - cz;
        simple = M(d - r > f.nearZ);
        const T den = (d - r) * (d + r);
        inv = T{} + 1.0f / den;
        sx2 = cx * cx + den;
        sy2 = cy * cy + den;
    }
    static inline void rect(const SphereFrame& f, const T& r, const T& cx, const T& cy, const T& d, const T& inv,
                            const T& sx, const T& sy, T& rx0, T& ry0, T& rx1, T& ry1)
    {
        const T qx0 = (cx * d - r * sx) * inv, qx1 = (cx * d + r * sx) * inv;
        const T qy0 = (cy * d - r * sy) * inv, qy1 = (cy * d + r * sy) * inv;
        rx0 = ((f.p00 * qx0 - f.p20) * 0.5f + 0.5f) * f.width;
        rx1 = ((f.p00 * qx1 - f.p20) * 0.5f + 0.5f) * f.width;
        ry0 = ((f.p11 * qy0 - f.p21) * 0.5f + 0.5f) * f.height;
        ry1 = ((f.p11 * qy1 - f.p21) * 0.5f + 0.5f) * f.height;
    }
    // Returns the cull mask pieces through references; `simple` lanes get rect.
    template <T (*SqrtFn)(T)>
    static inline void run(const SphereFrame& f, T x, T y, T z, T r, M& culled, M& simple, T& cx, T& cy, T& cz,
                           T& rx0, T& ry0, T& rx1, T& ry1)
    {
        T d, inv, sx2, sy2;
        cull(f, x, y, z, r, culled, simple, cx, cy, cz, d, inv, sx2, sy2);
        rect(f, r, cx, cy, d, inv, SqrtFn(sx2), SqrtFn(sy2), rx0, ry0, rx1, ry1);
    }
};

inline float scalarSqrt(float v) { return v > 0.0f ? std::sqrt(v) : 0.0f; }  // den>0 lanes only matter

// One light. Returns its status; for SphereSimple, rect holds the unclipped pixel rect.
inline SphereStatus sphereScalar(const SphereFrame& f, const glm::vec4& l, glm::vec3& c, glm::vec4& rect)
{
    bool culled = false, simple = false;
    float cx, cy, cz, x0, y0, x1, y1;
    SphereMath<float, bool>::run<scalarSqrt>(f, l.x, l.y, l.z, l.w, culled, simple, cx, cy, cz, x0, y0, x1, y1);
    c = glm::vec3(cx, cy, cz);
    rect = glm::vec4(x0, y0, x1, y1);
    if (culled) return SphereCulled;
    return simple ? SphereSimple : SphereGeneral;
}

#if defined(__SSE2__)
typedef float V4 __attribute__((vector_size(16)));
typedef int32_t M4 __attribute__((vector_size(16)));
inline V4 vecSqrt(V4 v)
{
    const V4 zero = {0, 0, 0, 0};
    const M4 pos = v > zero;
    V4 s = (V4)_mm_sqrt_ps((__m128)v);
    return (V4)((M4)s & pos);  // lanes <= 0: 0, as scalarSqrt
}

// Lights l[0..4): status, view centres, and for SphereSimple lanes the tile rect of the clipped
// pixel rect (tiles[k] = tx0, ty0, tx1, ty1; tx0 > tx1 when empty). The conversion equals
// tl_clipRectToViewport + tl_pixelRectToTiles exactly: on the clipped rect (x0 in [0, W),
// x1 in (0, W]) floor is truncation and ceil(q) - 1 is trunc(q) - (trunc(q) == q).
__attribute__((always_inline)) inline void sphereVec4(const SphereFrame& f, const glm::vec4* l, uint8_t status[4], float cOut[4][3],
                       int32_t tiles[4][4], float tileSize, int32_t tilesX, int32_t tilesY)
{
    const V4 x = {l[0].x, l[1].x, l[2].x, l[3].x}, y = {l[0].y, l[1].y, l[2].y, l[3].y};
    const V4 z = {l[0].z, l[1].z, l[2].z, l[3].z}, r = {l[0].w, l[1].w, l[2].w, l[3].w};
    M4 culled, simple;
    V4 cx, cy, cz, x0, y0, x1, y1;
    SphereMath<V4, M4>::run<vecSqrt>(f, x, y, z, r, culled, simple, cx, cy, cz, x0, y0, x1, y1);
    const V4 zero = {0, 0, 0, 0};
    const M4 empty = ~(x0 <= x1) | ~(y0 <= y1) | (x1 <= zero) | (y1 <= zero) | (x0 >= f.width) | (y0 >= f.height);
    const V4 cx0 = x0 < zero ? zero : x0, cy0 = y0 < zero ? zero : y0;
    const V4 cx1 = f.width < x1 ? f.width + zero : x1, cy1 = f.height < y1 ? f.height + zero : y1;
    // Dividing by a power of two is multiplying by its exact reciprocal: the same correctly
    // rounded result, without four divisions (the usual tile sizes are powers of two).
    V4 qx0, qy0, qx1, qy1;
    if (const uint32_t ts = uint32_t(tileSize); (ts & (ts - 1)) == 0 && float(ts) == tileSize) {
        const float inv = 1.0f / tileSize;
        qx0 = cx0 * inv, qy0 = cy0 * inv, qx1 = cx1 * inv, qy1 = cy1 * inv;
    } else {
        qx0 = cx0 / tileSize, qy0 = cy0 / tileSize, qx1 = cx1 / tileSize, qy1 = cy1 / tileSize;
    }
    const M4 lx = __builtin_convertvector(qx0, M4), ly = __builtin_convertvector(qy0, M4);
    M4 hx = __builtin_convertvector(qx1, M4), hy = __builtin_convertvector(qy1, M4);
    hx = hx + (__builtin_convertvector(hx, V4) == qx1);  // true lanes are -1
    hy = hy + (__builtin_convertvector(hy, V4) == qy1);
    const M4 lastX = {tilesX - 1, tilesX - 1, tilesX - 1, tilesX - 1}, lastY = {tilesY - 1, tilesY - 1, tilesY - 1, tilesY - 1};
    hx = hx > lastX ? lastX : hx;
    hy = hy > lastY ? lastY : hy;
    const M4 lx2 = lx > lastX ? lastX : lx, ly2 = ly > lastY ? lastY : ly;
    const M4 none = empty | (lx2 > hx) | (ly2 > hy);
    for (int k = 0; k < 4; ++k) {
        status[k] = culled[k] ? SphereCulled : (simple[k] ? SphereSimple : SphereGeneral);
        cOut[k][0] = cx[k];
        cOut[k][1] = cy[k];
        cOut[k][2] = cz[k];
        tiles[k][0] = none[k] ? 1 : lx2[k];
        tiles[k][1] = ly2[k];
        tiles[k][2] = none[k] ? 0 : hx[k];
        tiles[k][3] = hy[k];
    }
}
#endif

#if defined(__SSE2__)
// tl_sphereSpanOnLine (light_bounds.h) for four (light, screen line) pairs at once, operation for
// operation, so lane k equals the scalar call bit for bit (tested): view-space centres c, radii r,
// the lines' slopes k and q = sqrt(1 + k^2) (tl_screenLineSlope) with the scalar call's own
// per-line terms invQ = 1 / q and bMin = nearZ * q (per frame, not per light: they are off the
// latency chain), proj[0][0], proj[2][0] and the viewport width as in the scalar call. x0, x1: the
// span in pixels, (BIG, -BIG) when empty.
// Every branch of the scalar code becomes a lane mask; lanes a branch skips compute garbage
// (NaN) that the masks never let through.
inline V4 vecAbs(V4 v) { return (V4)((M4)v & 0x7fffffff); }
inline V4 vecSqrtRaw(V4 v) { return (V4)_mm_sqrt_ps((__m128)v); }
// The body of lineSpanVec4 / lineSpanVec8, written once for both vector widths (V, M: the float
// and mask vector types; ABS, SQRT: their |x| and raw square root). A macro rather than a
// template: GCC lowers generic vector code per function, so a template without the avx2 target
// would come out as SSE code before it is inlined into the 8-lane function.
#define TL_LINE_SPAN_BODY(V, M, ABS, SQRT) \
    const V zero = {}, big = zero + 1e30f; /* TL_BOUNDS_BIG */                                       \
    const V d0 = -cz;                                                                                \
    const V dist = (cy - k * d0) * invQ;                                                             \
    const M in = ~(ABS(dist) >= r);                                                                  \
    const V rho = SQRT(r * r - dist * dist);                                                         \
    const V tc = (k * cy + d0) * invQ;                                                               \
    /* tl_discRatioRange(a0 = c.x, b0 = tc, rho, bMin = nearZ * q): only its x and z matter here. */ \
    V rx = big, rz = -big;                                                                           \
    const M ok = ~(tc + rho <= bMin);                                                                \
    const V l2 = cx * cx + tc * tc;                                                                  \
    const V rho2 = rho * rho;                                                                        \
    const M tangent = ok & (l2 > rho2);                                                              \
    const V t2 = l2 - rho2;                                                                          \
    const V k1 = t2 / l2;                                                                            \
    const V k2 = rho * SQRT(t2) / l2;                                                                \
    const V p1x = cx * k1 - tc * k2, p1y = tc * k1 + cx * k2;                                        \
    const V p2x = cx * k1 + tc * k2, p2y = tc * k1 - cx * k2;                                        \
    M m = tangent & (p1y >= bMin);                                                                   \
    V ratio = p1x / p1y;                                                                             \
    rx = (m & (ratio < rx)) ? ratio : rx;                                                            \
    rz = (m & (ratio > rz)) ? ratio : rz;                                                            \
    m = tangent & (p2y >= bMin);                                                                     \
    ratio = p2x / p2y;                                                                               \
    rx = (m & (ratio < rx)) ? ratio : rx;                                                            \
    rz = (m & (ratio > rz)) ? ratio : rz;                                                            \
    const V h = bMin - tc;                                                                           \
    const M chord = ok & (ABS(h) < rho);                                                             \
    const V w = SQRT(rho2 - h * h);                                                                  \
    const V q0 = (cx - w) / bMin, q1 = (cx + w) / bMin;                                              \
    rx = (chord & (q0 < rx)) ? q0 : rx;                                                              \
    rz = (chord & (q1 > rz)) ? q1 : rz;                                                              \
    const M empty = ~in | (rx > rz);                                                                 \
    const V px0 = ((p00 * (rx * q) - p20) * 0.5f + 0.5f) * width;                                    \
    const V px1 = ((p00 * (rz * q) - p20) * 0.5f + 0.5f) * width;                                    \
    x0 = empty ? big : px0;                                                                          \
    x1 = empty ? -big : px1;
inline void lineSpanVec4(V4 cx, V4 cy, V4 cz, V4 r, V4 k, V4 q, V4 invQ, V4 bMin, float p00, float p20, float width,
                         V4& x0, V4& x1)
{
    TL_LINE_SPAN_BODY(V4, M4, vecAbs, vecSqrtRaw)
}
#endif

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define TL_SPHERE_AVX512 1
// 16 lights per step (callers check __builtin_cpu_supports("avx512f")): the same operations as
// sphereVec4 lane for lane, on 512-bit vectors. Sphere16 holds the per-lane results.
// (The tile-rect tail repeats sphereVec4's on purpose: a shared template without the avx512f
// target gets its 16-lane ops lowered to SSE before it is inlined here -- GCC 12 lowers vector
// ops per function, early -- and rects16Avx512 grew from 2.8 to 8.6 KB when tried, session 10.)
typedef float V16 __attribute__((vector_size(64)));
typedef int32_t M16 __attribute__((vector_size(64)));
struct Sphere16 {
    uint32_t culled, general;   // lane masks: culled; visible but reaching the near plane
    uint32_t none;              // simple lanes whose tile rect is empty (off screen)
    M16 tx0, ty0, tx1, ty1;     // tile rects of the simple lanes
    V16 cx, cy, cz;             // view-space centres
};
__attribute__((target("avx512f"), always_inline)) inline V16 vecSqrt16(V16 v)
{
    const V16 zero = {};
    const M16 pos = v > zero;
    const V16 s = (V16)_mm512_maskz_sqrt_ps(__mmask16(0xffff), (__m512)v);
    return (V16)((M16)s & pos);
}
__attribute__((target("avx512f"), always_inline)) inline M16 selectM16(M16 m, M16 a, M16 b) { return (m & a) | (~m & b); }
__attribute__((target("avx512f"), always_inline)) inline uint32_t laneMask16(M16 m)
{
    return uint32_t(_mm512_cmpneq_epi32_mask((__m512i)m, _mm512_setzero_si512()));
}

// Lights l[0..16).
__attribute__((target("avx512f"), always_inline)) inline void sphereVec16(const SphereFrame& f, const glm::vec4* l,
                                                                          Sphere16& o, float tileSize, int32_t tilesX,
                                                                          int32_t tilesY)
{
    // Four lights (xyzw) per load; x, y, z, r gathered by two-source permutes.
    const float* p = &l[0].x;
    const __m512 l0 = _mm512_loadu_ps(p), l1 = _mm512_loadu_ps(p + 16), l2 = _mm512_loadu_ps(p + 32),
                 l3 = _mm512_loadu_ps(p + 48);
    const __m512i lo = _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13, 17, 21, 25, 29);
    const __m512i hi = _mm512_setr_epi32(2, 6, 10, 14, 18, 22, 26, 30, 3, 7, 11, 15, 19, 23, 27, 31);
    const __m512i first = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23);
    const __m512i second = _mm512_setr_epi32(8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31);
    const __m512 xyAB = _mm512_permutex2var_ps(l0, lo, l1), xyCD = _mm512_permutex2var_ps(l2, lo, l3);
    const __m512 zwAB = _mm512_permutex2var_ps(l0, hi, l1), zwCD = _mm512_permutex2var_ps(l2, hi, l3);
    const V16 x = (V16)_mm512_permutex2var_ps(xyAB, first, xyCD), y = (V16)_mm512_permutex2var_ps(xyAB, second, xyCD);
    const V16 z = (V16)_mm512_permutex2var_ps(zwAB, first, zwCD), r = (V16)_mm512_permutex2var_ps(zwAB, second, zwCD);
    M16 culled, simple;
    V16 d, inv, sx2, sy2, x0, y0, x1, y1;
    SphereMath<V16, M16>::cull(f, x, y, z, r, culled, simple, o.cx, o.cy, o.cz, d, inv, sx2, sy2);
    SphereMath<V16, M16>::rect(f, r, o.cx, o.cy, d, inv, vecSqrt16(sx2), vecSqrt16(sy2), x0, y0, x1, y1);
    const V16 zero = {};
    const V16 width = zero + f.width, height = zero + f.height;
    const M16 empty = ~(x0 <= x1) | ~(y0 <= y1) | (x1 <= zero) | (y1 <= zero) | (x0 >= width) | (y0 >= height);
    const V16 cx0 = x0 < zero ? zero : x0, cy0 = y0 < zero ? zero : y0;
    const V16 cx1 = width < x1 ? width : x1, cy1 = height < y1 ? height : y1;
    V16 qx0, qy0, qx1, qy1;   // (see sphereVec4)
    if (const uint32_t ts = uint32_t(tileSize); (ts & (ts - 1)) == 0 && float(ts) == tileSize) {
        const float inv = 1.0f / tileSize;
        qx0 = cx0 * inv, qy0 = cy0 * inv, qx1 = cx1 * inv, qy1 = cy1 * inv;
    } else {
        qx0 = cx0 / tileSize, qy0 = cy0 / tileSize, qx1 = cx1 / tileSize, qy1 = cy1 / tileSize;
    }
    const M16 lx = __builtin_convertvector(qx0, M16), ly = __builtin_convertvector(qy0, M16);
    M16 hx = __builtin_convertvector(qx1, M16), hy = __builtin_convertvector(qy1, M16);
    hx = hx + (__builtin_convertvector(hx, V16) == qx1);
    hy = hy + (__builtin_convertvector(hy, V16) == qy1);
    const M16 lastX = M16{} + (tilesX - 1), lastY = M16{} + (tilesY - 1);
    hx = hx > lastX ? lastX : hx;
    hy = hy > lastY ? lastY : hy;
    const M16 lx2 = lx > lastX ? lastX : lx, ly2 = ly > lastY ? lastY : ly;
    const M16 none = empty | (lx2 > hx) | (ly2 > hy);
    o.culled = laneMask16(culled);
    o.general = ~o.culled & ~laneMask16(simple) & 0xffffu;
    o.none = laneMask16(none);
    o.tx0 = selectM16(none, M16{} + 1, lx2);
    o.ty0 = ly2;
    o.tx1 = selectM16(none, M16{}, hx);
    o.ty1 = hy;
}

// 8 lights per step on AVX2 (callers check __builtin_cpu_supports("avx2")): sphereVec16's
// operations lane for lane on 256-bit vectors (repeated for the same reason: a template without
// the target would be lowered to SSE before it is inlined). Sphere8 holds the per-lane results.
typedef float V8 __attribute__((vector_size(32)));
typedef int32_t M8 __attribute__((vector_size(32)));
struct Sphere8 {
    uint32_t culled, general;   // lane masks, as Sphere16's
    uint32_t none;
    M8 tx0, ty0, tx1, ty1;
    V8 cx, cy, cz;
};
__attribute__((target("avx2"), always_inline)) inline V8 vecSqrt8(V8 v)
{
    const V8 zero = {};
    const M8 pos = v > zero;
    const V8 s = (V8)_mm256_sqrt_ps((__m256)v);
    return (V8)((M8)s & pos);
}
__attribute__((target("avx2"), always_inline)) inline M8 selectM8(M8 m, M8 a, M8 b) { return (m & a) | (~m & b); }
__attribute__((target("avx2"), always_inline)) inline uint32_t laneMask8(M8 m)
{
    return uint32_t(_mm256_movemask_ps((__m256)m));   // (lanes are all ones or all zeros)
}

// Lights l[0..8).
__attribute__((target("avx2"), always_inline)) inline void sphereVec8(const SphereFrame& f, const glm::vec4* l, Sphere8& o,
                                                                      float tileSize, int32_t tilesX, int32_t tilesY)
{
    // Two lights (xyzw) per load; a 4x4 transpose per 128-bit half gives lanes 0 2 4 6 1 3 5 7,
    // put back in order by one permute per field.
    const float* p = &l[0].x;
    const __m256 a = _mm256_loadu_ps(p), b = _mm256_loadu_ps(p + 8), c = _mm256_loadu_ps(p + 16),
                 d8 = _mm256_loadu_ps(p + 24);
    const __m256 t0 = _mm256_unpacklo_ps(a, b), t1 = _mm256_unpackhi_ps(a, b);
    const __m256 t2 = _mm256_unpacklo_ps(c, d8), t3 = _mm256_unpackhi_ps(c, d8);
    const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
    const V8 x = (V8)_mm256_permutevar8x32_ps(_mm256_shuffle_ps(t0, t2, 0x44), order);
    const V8 y = (V8)_mm256_permutevar8x32_ps(_mm256_shuffle_ps(t0, t2, 0xee), order);
    const V8 z = (V8)_mm256_permutevar8x32_ps(_mm256_shuffle_ps(t1, t3, 0x44), order);
    const V8 r = (V8)_mm256_permutevar8x32_ps(_mm256_shuffle_ps(t1, t3, 0xee), order);
    M8 culled, simple;
    V8 d, inv, sx2, sy2, x0, y0, x1, y1;
    SphereMath<V8, M8>::cull(f, x, y, z, r, culled, simple, o.cx, o.cy, o.cz, d, inv, sx2, sy2);
    SphereMath<V8, M8>::rect(f, r, o.cx, o.cy, d, inv, vecSqrt8(sx2), vecSqrt8(sy2), x0, y0, x1, y1);
    const V8 zero = {};
    const V8 width = zero + f.width, height = zero + f.height;
    const M8 empty = ~(x0 <= x1) | ~(y0 <= y1) | (x1 <= zero) | (y1 <= zero) | (x0 >= width) | (y0 >= height);
    const V8 cx0 = x0 < zero ? zero : x0, cy0 = y0 < zero ? zero : y0;
    const V8 cx1 = width < x1 ? width : x1, cy1 = height < y1 ? height : y1;
    V8 qx0, qy0, qx1, qy1;   // (see sphereVec4)
    if (const uint32_t ts = uint32_t(tileSize); (ts & (ts - 1)) == 0 && float(ts) == tileSize) {
        const float inv = 1.0f / tileSize;
        qx0 = cx0 * inv, qy0 = cy0 * inv, qx1 = cx1 * inv, qy1 = cy1 * inv;
    } else {
        qx0 = cx0 / tileSize, qy0 = cy0 / tileSize, qx1 = cx1 / tileSize, qy1 = cy1 / tileSize;
    }
    const M8 lx = __builtin_convertvector(qx0, M8), ly = __builtin_convertvector(qy0, M8);
    M8 hx = __builtin_convertvector(qx1, M8), hy = __builtin_convertvector(qy1, M8);
    hx = hx + (__builtin_convertvector(hx, V8) == qx1);
    hy = hy + (__builtin_convertvector(hy, V8) == qy1);
    const M8 lastX = M8{} + (tilesX - 1), lastY = M8{} + (tilesY - 1);
    hx = hx > lastX ? lastX : hx;
    hy = hy > lastY ? lastY : hy;
    const M8 lx2 = lx > lastX ? lastX : lx, ly2 = ly > lastY ? lastY : ly;
    const M8 none = empty | (lx2 > hx) | (ly2 > hy);
    o.culled = laneMask8(culled);
    o.general = ~o.culled & ~laneMask8(simple) & 0xffu;
    o.none = laneMask8(none);
    o.tx0 = selectM8(none, M8{} + 1, lx2);
    o.ty0 = ly2;
    o.tx1 = selectM8(none, M8{}, hx);
    o.ty1 = hy;
}

// lineSpanVec4 in 8 lanes (AVX2; callers check avx2Enabled()): the same body (TL_LINE_SPAN_BODY),
// tested against the scalar call like it.
__attribute__((target("avx2"), always_inline)) inline V8 vecAbs8(V8 v) { return (V8)((M8)v & 0x7fffffff); }
__attribute__((target("avx2"), always_inline)) inline V8 vecSqrtRaw8(V8 v) { return (V8)_mm256_sqrt_ps((__m256)v); }
__attribute__((target("avx2"), always_inline)) inline void lineSpanVec8(V8 cx, V8 cy, V8 cz, V8 r, V8 k, V8 q, V8 invQ, V8 bMin,
                                                                          float p00, float p20, float width, V8& x0, V8& x1)
{
    TL_LINE_SPAN_BODY(V8, M8, vecAbs8, vecSqrtRaw8)
}
#endif

}  // namespace tl::binning::detail
