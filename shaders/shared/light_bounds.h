// light_bounds.h: screen bounds of a point light's sphere, and sphere-vs-tile tests.
// Seen by C++ (namespace tl::gpu, via tl_compat.h) and #included by GLSL 4.50 compute shaders,
// so it keeps to the common subset: no references, no swizzles (GLM has them off), `f` literals.
//
// Conventions
//   view space  right-handed, camera at the origin looking down -Z; depth d = -z.
//   proj        a perspective matrix (glm::perspective / glm::frustum, OpenGL NDC z in [-1,1]);
//               clip.w = -z. Near/far are read back from it (tl_projNearFar).
//   pixels      window coordinates, (0,0) bottom-left; pixel px covers [px, px+1).
//   rect        vec4(minX, minY, maxX, maxY) in pixels, clipped to the viewport. The sphere's
//               projection lies inside it. Empty when !(min <= max) (tl_rectIsEmpty).
//
// Three bound methods, from exact to broken:
//   tl_boundsSphere        exact rectangle of the perspective-projected sphere clipped by the near
//                          plane. Per axis it is a 2D problem (Lauritzen's clip region, Mara &
//                          McGuire 2013): the extremes of x/d over the disc in the (x, d) plane,
//                          clipped to d >= near, are either the tangent points of the lines
//                          through the eye, or the ends of the chord d = near. So spheres crossing
//                          the near plane, or holding the camera, are handled exactly (a camera
//                          inside a light gives the full screen) instead of being lost.
//   tl_boundsAabbCorners   the thesis's 8 corners of the world AABB, made safe: any corner at or
//                          behind the eye (w <= TL_BOUNDS_W_EPS) gives the full screen.
//   tl_boundsNaiveCorners  the thesis as written: divide by w whatever its sign. Corners behind
//                          the eye flip, the rectangle shrinks and lights crossing the near plane
//                          go missing. Kept to measure exactly that.
#ifndef TL_LIGHT_BOUNDS_H
#define TL_LIGHT_BOUNDS_H
#include "tl_compat.h"

TL_NAMESPACE_BEGIN

TL_CONST float TL_BOUNDS_BIG = 1e30f;     // "infinite" pixel coordinate of an empty rect / span
TL_CONST float TL_BOUNDS_W_EPS = 1e-5f;   // corners with clip w at or below this count as behind

// ---- Rectangles -------------------------------------------------------------------------
TL_FN vec4 tl_emptyRect() { return vec4(TL_BOUNDS_BIG, TL_BOUNDS_BIG, -TL_BOUNDS_BIG, -TL_BOUNDS_BIG); }
TL_FN vec4 tl_fullRect(TL_IN(vec2) viewport) { return vec4(0.0f, 0.0f, viewport.x, viewport.y); }
// Written so that NaN coordinates (naive corners at w = 0) also count as empty.
TL_FN bool tl_rectIsEmpty(TL_IN(vec4) r) { return !(r.x <= r.z) || !(r.y <= r.w); }

// Clip to [0,W]x[0,H]; a rect that covers no pixel (touching an edge from outside) is empty.
TL_FN vec4 tl_clipRectToViewport(TL_IN(vec4) r, TL_IN(vec2) viewport)
{
    if (tl_rectIsEmpty(r) || r.z <= 0.0f || r.w <= 0.0f || r.x >= viewport.x || r.y >= viewport.y)
        return tl_emptyRect();
    return vec4(max(r.x, 0.0f), max(r.y, 0.0f), min(r.z, viewport.x), min(r.w, viewport.y));
}

// ---- Projection helpers -----------------------------------------------------------------
// For an OpenGL perspective matrix: P[2][2] = -(f+n)/(f-n), P[3][2] = -2fn/(f-n).
TL_FN vec2 tl_projNearFar(TL_IN(mat4) proj)
{
    return vec2(proj[3][2] / (proj[2][2] - 1.0f), proj[3][2] / (proj[2][2] + 1.0f));
}

TL_FN vec4 tl_projRow(TL_IN(mat4) m, int i) { return vec4(m[0][i], m[1][i], m[2][i], m[3][i]); }

// Ratio x/d (or y/d) of a view-space point to a pixel coordinate: ndc = P00 * x/d - P20.
TL_FN float tl_ratioToPixelX(float ratio, TL_IN(mat4) proj, TL_IN(vec2) viewport)
{
    return ((proj[0][0] * ratio - proj[2][0]) * 0.5f + 0.5f) * viewport.x;
}
TL_FN float tl_ratioToPixelY(float ratio, TL_IN(mat4) proj, TL_IN(vec2) viewport)
{
    return ((proj[1][1] * ratio - proj[2][1]) * 0.5f + 0.5f) * viewport.y;
}

// ---- Planes -----------------------------------------------------------------------------
// Signed distance of p to plane (n.xyz, w) with plane n.p + w >= 0 inside (n need not be unit).
TL_FN float tl_planeDistance(TL_IN(vec4) plane, TL_IN(vec3) p)
{
    vec3 n = vec3(plane.x, plane.y, plane.z);
    return (dot(n, p) + plane.w) / length(n);
}

TL_FN bool tl_sphereOutsidePlane(TL_IN(vec4) plane, TL_IN(vec3) c, float r)
{
    return tl_planeDistance(plane, c) < -r;
}

// Sphere vs the 6 planes of the frustum whose NDC x/y bounds are ndc = (x0, y0, x1, y1)
// (Gribb-Hartmann: clip.x - x0 * clip.w >= 0 and so on; near/far from rows 2 and 3).
// Conservative: a sphere just outside a frustum edge or corner may pass.
TL_FN bool tl_sphereInNdcFrustum(TL_IN(vec3) c, float r, TL_IN(mat4) proj, TL_IN(vec4) ndc)
{
    vec4 row0 = tl_projRow(proj, 0);
    vec4 row1 = tl_projRow(proj, 1);
    vec4 row2 = tl_projRow(proj, 2);
    vec4 row3 = tl_projRow(proj, 3);
    if (tl_sphereOutsidePlane(row3 + row2, c, r)) return false;             // near
    if (tl_sphereOutsidePlane(row3 - row2, c, r)) return false;             // far
    if (tl_sphereOutsidePlane(row0 - ndc.x * row3, c, r)) return false;     // left
    if (tl_sphereOutsidePlane(ndc.z * row3 - row0, c, r)) return false;     // right
    if (tl_sphereOutsidePlane(row1 - ndc.y * row3, c, r)) return false;     // bottom
    if (tl_sphereOutsidePlane(ndc.w * row3 - row1, c, r)) return false;     // top
    return true;
}

// Frustum cull of a view-space sphere against the whole view frustum (near/far included).
TL_FN bool tl_sphereInFrustum(TL_IN(vec3) c, float r, TL_IN(mat4) proj)
{
    return tl_sphereInNdcFrustum(c, r, proj, vec4(-1.0f, -1.0f, 1.0f, 1.0f));
}

// Pixel rect of tile (tx, ty): its real pixels, so right/top edge tiles may be partial.
TL_FN vec4 tl_tilePixelRect(uint tx, uint ty, uint tileSize, TL_IN(vec2) viewport)
{
    float s = float(tileSize);
    float x0 = float(tx) * s;
    float y0 = float(ty) * s;
    return vec4(x0, y0, min(x0 + s, viewport.x), min(y0 + s, viewport.y));
}

// Sphere vs the frustum of the pixel rect (4 side planes through the eye + near/far).
TL_FN bool tl_sphereIntersectsPixelRect(TL_IN(vec3) c, float r, TL_IN(mat4) proj,
                                        TL_IN(vec2) viewport, TL_IN(vec4) rect)
{
    vec4 ndc = vec4(rect.x / viewport.x, rect.y / viewport.y, rect.z / viewport.x, rect.w / viewport.y)
               * 2.0f - 1.0f;
    return tl_sphereInNdcFrustum(c, r, proj, ndc);
}

// The `planes` refinement: sphere (view space) vs the frustum of tile (tx, ty).
TL_FN bool tl_sphereIntersectsTile(TL_IN(vec3) c, float r, TL_IN(mat4) proj, TL_IN(vec2) viewport,
                                   uint tx, uint ty, uint tileSize)
{
    return tl_sphereIntersectsPixelRect(c, r, proj, viewport, tl_tilePixelRect(tx, ty, tileSize, viewport));
}

// ---- Exact sphere projection ------------------------------------------------------------
// 2D core. Extremes of a/b over the disc (centre (a0, b0), radius rho) cut to b >= bMin > 0.
// Returns vec4(minRatio, b at min, maxRatio, b at max); empty (x > z) when nothing is left.
// Candidates: the two tangent points of lines through the origin (when the origin is outside
// the disc and the point survives the cut), and the two ends of the chord b = bMin.
TL_FN vec4 tl_discRatioRange(float a0, float b0, float rho, float bMin)
{
    vec4 res = vec4(TL_BOUNDS_BIG, 0.0f, -TL_BOUNDS_BIG, 0.0f);
    if (b0 + rho <= bMin) return res;
    float l2 = a0 * a0 + b0 * b0;
    float rho2 = rho * rho;
    if (l2 > rho2) {
        // Tangent points T = C (t^2/L^2) +- C_perp (rho t / L^2), C_perp = (-b0, a0), t^2 = L^2 - rho^2.
        float t2 = l2 - rho2;
        float k1 = t2 / l2;
        float k2 = rho * sqrt(t2) / l2;
        vec2 p1 = vec2(a0 * k1 - b0 * k2, b0 * k1 + a0 * k2);
        vec2 p2 = vec2(a0 * k1 + b0 * k2, b0 * k1 - a0 * k2);
        if (p1.y >= bMin) {
            float q = p1.x / p1.y;
            if (q < res.x) res = vec4(q, p1.y, res.z, res.w);
            if (q > res.z) res = vec4(res.x, res.y, q, p1.y);
        }
        if (p2.y >= bMin) {
            float q = p2.x / p2.y;
            if (q < res.x) res = vec4(q, p2.y, res.z, res.w);
            if (q > res.z) res = vec4(res.x, res.y, q, p2.y);
        }
    }
    float h = bMin - b0;
    if (abs(h) < rho) {
        float w = sqrt(rho2 - h * h);
        float q0 = (a0 - w) / bMin;
        float q1 = (a0 + w) / bMin;
        if (q0 < res.x) res = vec4(q0, bMin, res.z, res.w);
        if (q1 > res.z) res = vec4(res.x, res.y, q1, bMin);
    }
    return res;
}

// Exact pixel rect of the near-clipped sphere, no frustum cull (the caller did it).
TL_FN vec4 tl_boundsSphereUnculled(TL_IN(vec3) c, float r, TL_IN(mat4) proj, TL_IN(vec2) viewport)
{
    float nearZ = tl_projNearFar(proj).x;
    vec4 xr = tl_discRatioRange(c.x, -c.z, r, nearZ);
    vec4 yr = tl_discRatioRange(c.y, -c.z, r, nearZ);
    if (xr.x > xr.z || yr.x > yr.z) return tl_emptyRect();
    vec4 rect = vec4(tl_ratioToPixelX(xr.x, proj, viewport), tl_ratioToPixelY(yr.x, proj, viewport),
                     tl_ratioToPixelX(xr.z, proj, viewport), tl_ratioToPixelY(yr.z, proj, viewport));
    return tl_clipRectToViewport(rect, viewport);
}

// Exact pixel rect of a view-space sphere; empty when culled by the frustum or fully in front of
// the near plane (between eye and near, or behind the eye).
TL_FN vec4 tl_boundsSphere(TL_IN(vec3) c, float r, TL_IN(mat4) proj, TL_IN(vec2) viewport)
{
    if (!tl_sphereInFrustum(c, r, proj)) return tl_emptyRect();
    return tl_boundsSphereUnculled(c, r, proj, viewport);
}

// Where the near-clipped sphere's projection reaches furthest left and right:
// vec4(minX, pixel y there, maxX, pixel y there). Both points have view y = c.y (tangent planes
// containing the y axis touch at y = c.y; so does the near-plane disc's x extreme).
TL_FN vec4 tl_sphereExtremesX(TL_IN(vec3) c, float r, TL_IN(mat4) proj, TL_IN(vec2) viewport)
{
    float nearZ = tl_projNearFar(proj).x;
    vec4 xr = tl_discRatioRange(c.x, -c.z, r, nearZ);
    if (xr.x > xr.z) return tl_emptyRect();
    return vec4(tl_ratioToPixelX(xr.x, proj, viewport), tl_ratioToPixelY(c.y / xr.y, proj, viewport),
                tl_ratioToPixelX(xr.z, proj, viewport), tl_ratioToPixelY(c.y / xr.w, proj, viewport));
}

// Screen line y = pixelY as the plane through the eye where view y = k d; q = sqrt(1 + k^2).
// Depends on the line only: per frame, binners compute it once per tile-row boundary.
TL_FN vec2 tl_screenLineSlope(TL_IN(mat4) proj, TL_IN(vec2) viewport, float pixelY)
{
    float k = ((pixelY / viewport.y * 2.0f - 1.0f) + proj[2][1]) / proj[1][1];
    return vec2(k, sqrt(1.0f + k * k));
}

// x span (pixels, unclipped) where the near-clipped sphere's projection meets the screen line
// with slope (k, q) (tl_screenLineSlope): the circle where the sphere meets the line's plane,
// solved as the same 2D problem in that plane (s = x, t = distance along (0,k,-1)/q, d = t/q).
// Empty (x > y) when the line misses.
TL_FN vec2 tl_sphereSpanOnLine(TL_IN(vec3) c, float r, TL_IN(vec2) kq, float nearZ, TL_IN(mat4) proj,
                               TL_IN(vec2) viewport)
{
    float d0 = -c.z;
    float invQ = 1.0f / kq.y;
    float dist = (c.y - kq.x * d0) * invQ;
    if (abs(dist) >= r) return vec2(TL_BOUNDS_BIG, -TL_BOUNDS_BIG);
    float rho = sqrt(r * r - dist * dist);
    float tc = (kq.x * c.y + d0) * invQ;
    vec4 s = tl_discRatioRange(c.x, tc, rho, nearZ * kq.y);
    if (s.x > s.z) return vec2(TL_BOUNDS_BIG, -TL_BOUNDS_BIG);
    return vec2(tl_ratioToPixelX(s.x * kq.y, proj, viewport), tl_ratioToPixelX(s.z * kq.y, proj, viewport));
}

TL_FN vec2 tl_sphereSpanAtPixelY(TL_IN(vec3) c, float r, TL_IN(mat4) proj, TL_IN(vec2) viewport,
                                 float pixelY)
{
    return tl_sphereSpanOnLine(c, r, tl_screenLineSlope(proj, viewport, pixelY), tl_projNearFar(proj).x,
                               proj, viewport);
}

// x span of the projection inside the screen row band [y0, y1]. The projection is convex, so its
// extreme over the band is the global extreme when that lies in the band, else it sits on one of
// the band's edge lines (spans at y0 and y1, empty spans ignored by min/max). Concavity of the
// region's right edge x(y) even says which line: the one nearer the extreme (CpuBinner uses
// that to evaluate one line per side instead of two).
TL_FN vec2 tl_sphereRowSpan(TL_IN(vec4) extremes, TL_IN(vec2) spanAtY0, TL_IN(vec2) spanAtY1,
                            float y0, float y1)
{
    float lo = (extremes.y >= y0 && extremes.y <= y1) ? extremes.x : min(spanAtY0.x, spanAtY1.x);
    float hi = (extremes.w >= y0 && extremes.w <= y1) ? extremes.z : max(spanAtY0.y, spanAtY1.y);
    return vec2(lo, hi);
}

// ---- Thesis corner methods (world-space AABB, viewProj) ---------------------------------
TL_FN vec3 tl_aabbCorner(TL_IN(vec3) c, float r, int i)
{
    return c + vec3((i & 1) != 0 ? r : -r, (i & 2) != 0 ? r : -r, (i & 4) != 0 ? r : -r);
}

TL_FN vec4 tl_ndcRectToPixels(TL_IN(vec4) ndc, TL_IN(vec2) viewport)
{
    vec4 px = (ndc * 0.5f + 0.5f) * vec4(viewport.x, viewport.y, viewport.x, viewport.y);
    return tl_clipRectToViewport(px, viewport);
}

// Safe: boxes fully in front of the near plane or beyond the far plane are empty; any corner at
// or behind the eye makes the rect the full screen (conservative).
TL_FN vec4 tl_boundsAabbCorners(TL_IN(vec3) cWorld, float r, TL_IN(mat4) viewProj, TL_IN(vec2) viewport)
{
    vec4 ndc = tl_emptyRect();
    bool behind = false;
    int nearOut = 0;
    int farOut = 0;
    for (int i = 0; i < 8; ++i) {
        vec4 clip = viewProj * vec4(tl_aabbCorner(cWorld, r, i), 1.0f);
        if (clip.z < -clip.w) nearOut += 1;
        if (clip.z > clip.w) farOut += 1;
        if (clip.w <= TL_BOUNDS_W_EPS) {
            behind = true;
        } else {
            float x = clip.x / clip.w;
            float y = clip.y / clip.w;
            ndc = vec4(min(ndc.x, x), min(ndc.y, y), max(ndc.z, x), max(ndc.w, y));
        }
    }
    if (nearOut == 8 || farOut == 8) return tl_emptyRect();
    if (behind) return tl_fullRect(viewport);
    return tl_ndcRectToPixels(ndc, viewport);
}

// Exactly the thesis: divide every corner by w, take min/max. Loses lights crossing the near plane.
TL_FN vec4 tl_boundsNaiveCorners(TL_IN(vec3) cWorld, float r, TL_IN(mat4) viewProj, TL_IN(vec2) viewport)
{
    vec4 ndc = tl_emptyRect();
    for (int i = 0; i < 8; ++i) {
        vec4 clip = viewProj * vec4(tl_aabbCorner(cWorld, r, i), 1.0f);
        float x = clip.x / clip.w;
        float y = clip.y / clip.w;
        ndc = vec4(min(ndc.x, x), min(ndc.y, y), max(ndc.z, x), max(ndc.w, y));
    }
    return tl_ndcRectToPixels(ndc, viewport);
}

// ---- Pixels to tiles --------------------------------------------------------------------
// Pixels [x0, x1) -> tiles floor(x0/S) .. ceil(x1/S)-1, clamped to [0, n-1]; ivec2(1, 0) if none.
TL_FN ivec2 tl_pixelSpanToTiles(float x0, float x1, uint tileSize, uint n)
{
    if (!(x0 <= x1)) return ivec2(1, 0);
    float s = float(tileSize);
    float last = float(n) - 1.0f;
    float lo = floor(x0 / s);
    float hi = ceil(x1 / s) - 1.0f;
    if (hi < 0.0f || lo > last || lo > hi) return ivec2(1, 0);
    return ivec2(int(max(lo, 0.0f)), int(min(hi, last)));
}

// ivec4(tx0, ty0, tx1, ty1) inclusive; empty (x > z) when the rect is empty or off the grid.
TL_FN ivec4 tl_pixelRectToTiles(TL_IN(vec4) rect, uint tileSize, uint tilesX, uint tilesY)
{
    ivec2 tx = tl_pixelSpanToTiles(rect.x, rect.z, tileSize, tilesX);
    ivec2 ty = tl_pixelSpanToTiles(rect.y, rect.w, tileSize, tilesY);
    if (tx.x > tx.y || ty.x > ty.y) return ivec4(1, 1, 0, 0);
    return ivec4(tx.x, ty.x, tx.y, ty.y);
}

TL_NAMESPACE_END

#endif  // TL_LIGHT_BOUNDS_H
