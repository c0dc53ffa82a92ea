#version 450 core
// edge_mask.frag: MSAA edge detection (Lauritzen 2010, "Deferred Rendering for Current and
// Future Rendering Pipelines"). Fullscreen, per pixel: a pixel whose samples do not all hold
// the same G-buffer value (gbufferEqual: bit-exact) survives and the stencil op marks it 1;
// every other pixel discards. The lighting passes then shade per sample only where stencil = 1.
#include "gbuffer_read.glsl"

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    int n = gbufferSamples();
    GSample g0 = gbufferFetch(p, 0);
    for (int i = 1; i < n; ++i)
        if (!gbufferEqual(g0, gbufferFetch(p, i))) return;
    discard;
}
