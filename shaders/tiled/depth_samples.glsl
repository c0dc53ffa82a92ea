// depth_samples.glsl: reading the depth pre-pass per sample, for the passes that reduce it per
// tile (tile_depth.comp: depth bounds; clustered/cluster_occupancy.comp: occupied clusters).
// MSAA: the shading pass evaluates each fragment at the pixel centre, which for a partly
// covered pixel is the triangle's plane extrapolated off the samples. Each sample therefore
// stands for the window-depth interval d +- 0.75 * g, g = the largest depth step to the same
// sample of the 4 neighbour pixels and to the pixel's other samples (covered ones): a local
// bound on the plane's slope. A heuristic (a sub-pixel sliver's slope is not in the depth
// buffer), it only widens ranges, and single-sampled targets need none of it.
#ifndef TL_DEPTH_SAMPLES_GLSL
#define TL_DEPTH_SAMPLES_GLSL
#include "frame.glsl"

#if TL_DEPTH_MSAA
layout(binding = 3) uniform sampler2DMS uDepthTex;   // TL_TEX_DEPTH
#else
layout(binding = 3) uniform sampler2D uDepthTex;     // TL_TEX_DEPTH
#endif

float fetchDepth(ivec2 p, int s) {
#if TL_DEPTH_MSAA
    return texelFetch(uDepthTex, p, s).r;
#else
    return texelFetch(uDepthTex, p, 0).r;
#endif
}

// The window-depth interval sample s of pixel p stands for (see the top); x > y: no geometry.
vec2 sampleInterval(ivec2 p, int s, int samples) {
    float d = fetchDepth(p, s);
    if (d >= 1.0) return vec2(1.0, 0.0);
#if TL_DEPTH_MSAA
    float g = 0.0;
    ivec2 vp = ivec2(uFrame.viewport.xy);
    const ivec2 nb[4] = ivec2[4](ivec2(-1, 0), ivec2(1, 0), ivec2(0, -1), ivec2(0, 1));
    for (int k = 0; k < 4; ++k) {
        ivec2 q = p + nb[k];
        if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, vp))) continue;
        float e = fetchDepth(q, s);
        if (e < 1.0) g = max(g, abs(e - d));
    }
    for (int k = 0; k < samples; ++k) {
        float e = fetchDepth(p, k);
        if (e < 1.0) g = max(g, abs(e - d));
    }
    return vec2(max(d - 0.75 * g, 0.0), min(d + 0.75 * g, 1.0));
#else
    return vec2(d);
#endif
}

#endif
