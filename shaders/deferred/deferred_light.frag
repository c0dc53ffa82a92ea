#version 450 core
// deferred_light.frag: the deferred lighting passes. Rebuilds forward's Surface from the
// G-buffer and calls the same shadeAmbient() / shadeLight() (shading.glsl).
// Permutations:
//   TL_AMBIENT     1: fullscreen ambient pass (written once, no blending)
//                  0: one light per fragment of its proxy volume (blended additively)
//   TL_GBUFFER_MS  multisample G-buffer
//   TL_PER_SAMPLE  1: runs per sample (reads gl_SampleID) and shades that sample — drawn only
//                  where the edge mask (stencil 1) says a pixel's samples differ;
//                  0: runs per pixel, shades sample 0 and the result goes to every covered
//                  sample — exact where all samples are equal (stencil 0).
#include "gbuffer_read.glsl"

#ifndef TL_PER_SAMPLE
#define TL_PER_SAMPLE 0
#endif

#if !TL_AMBIENT
flat in uint vLight;
#endif

layout(location = 0) out vec4 oColor;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
#if TL_PER_SAMPLE
    GSample g = gbufferFetch(p, gl_SampleID);
#else
    GSample g = gbufferFetch(p, 0);
#endif
    if (gbufferIsBackground(g)) discard;
    Surface s = gbufferSurface(g, p);
#if TL_AMBIENT
    oColor = vec4(shadeAmbient(s), 1.0);
#else
    vec3 V = normalize(uFrame.cameraPos.xyz - s.position);
    oColor = vec4(shadeLight(lights[vLight], s, V), 0.0);
#endif
}
