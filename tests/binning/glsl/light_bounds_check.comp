#version 450
// Compiles shaders/shared/light_bounds.h as GLSL: every function is called once so that
// glslangValidator type-checks all of them (ctest binning_glsl_light_bounds; -G: OpenGL
// SPIR-V, the mode in which glslang honours #include).
#extension GL_GOOGLE_include_directive : require
#include "light_bounds.h"

layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Out { vec4 v[]; } o;
layout(std430, binding = 1) buffer OutI { ivec4 t[]; } oi;

void main()
{
    mat4 proj = mat4(1.0);
    vec2 vp = vec2(1920.0, 1080.0);
    vec3 c = vec3(0.0, 0.0, -5.0);
    float r = 1.0f;
    o.v[0] = tl_boundsSphere(c, r, proj, vp);
    o.v[1] = tl_boundsAabbCorners(c, r, proj, vp);
    o.v[2] = tl_boundsNaiveCorners(c, r, proj, vp);
    o.v[3] = tl_sphereExtremesX(c, r, proj, vp);
    vec2 s0 = tl_sphereSpanAtPixelY(c, r, proj, vp, 100.0f);
    vec2 s1 = tl_sphereSpanAtPixelY(c, r, proj, vp, 116.0f);
    o.v[4] = vec4(tl_sphereRowSpan(o.v[3], s0, s1, 100.0f, 116.0f), tl_projNearFar(proj));
    bool a = tl_sphereInFrustum(c, r, proj);
    bool b = tl_sphereIntersectsTile(c, r, proj, vp, 3u, 4u, 16u);
    bool e = tl_rectIsEmpty(o.v[0]);
    o.v[5] = vec4(a ? 1.0 : 0.0, b ? 1.0 : 0.0, e ? 1.0 : 0.0, tl_planeDistance(vec4(0, 0, 1, 0), c));
    oi.t[0] = tl_pixelRectToTiles(o.v[0], 16u, 120u, 68u);
}
