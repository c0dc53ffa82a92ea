#version 450 core
// gbuffer.frag: the deferred geometry pass (opaque + alpha-masked; transparent surfaces never
// enter the G-buffer). materialSurface() is the same call forward.frag makes, so the surface
// the lighting passes rebuild is the one forward shades:
//   0 RGBA16F  albedo.rgb (linear, as sampled), specular
//   1 RG16     octahedral normal (gbuffer_pack.glsl)
//   2 RG32F    gl_FragCoord.z, shininess
// Why the depth again, next to the depth buffer: with MSAA the depth buffer holds per-sample
// depths, but forward evaluates a fragment at the pixel centre and writes that one colour to
// every covered sample. gl_FragCoord.z is the covering triangle's depth at the pixel centre, so
// (pixel centre, this depth) rebuilds exactly forward's interpolated worldPos per sample.
// At MSAA 1 it equals the depth buffer.
#include "material.glsl"
#include "gbuffer_pack.glsl"

layout(location = 0) out vec4 oAlbedoSpec;
layout(location = 1) out vec2 oNormal;
layout(location = 2) out vec2 oDepthShininess;

void main() {
    Surface s = materialSurface();   // alpha test (discard) inside
    oAlbedoSpec = vec4(s.albedo.rgb, s.specular);
    oNormal = tl_octEncode(s.normal);
    oDepthShininess = vec2(gl_FragCoord.z, s.shininess);
}
