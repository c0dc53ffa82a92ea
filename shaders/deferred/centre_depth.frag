#version 450 core
// centre_depth.frag: MSAA only, runs per sample (reads gl_SampleID). Copies the G-buffer's
// centre depth (gl_FragCoord.z of the covering triangle at the pixel centre, gbuffer.frag) into
// the lighting depth buffer, so the light volumes' depth test judges the very point the
// lighting shader rebuilds and shades — not the sample's own depth, which on a grazing surface
// (a floor seen from 1.7 m at 20 m) can lie a metre behind it, inside one non-edge pixel.
#define TL_GBUFFER_MS 1
#include "gbuffer_read.glsl"

void main() {
    gl_FragDepth = gbufferFetch(ivec2(gl_FragCoord.xy), gl_SampleID).depthShininess.x;
}
