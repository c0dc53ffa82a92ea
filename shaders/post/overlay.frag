#version 450 core
// overlay.frag: per-tile heatmaps drawn over the final image (blended).
//   TL_OVERLAY_COUNT       lights per tile on a viridis-like ramp scaled to the tile depth;
//                          black = 0, magenta = exactly at the cap, white = over the cap
//                          (lights were dropped) — AMD ForwardPlus11's convention
//   TL_OVERLAY_SATURATION  dropped lights per tile, transparent where nothing dropped,
//                          yellow -> red up to uScale dropped
//   TL_OVERLAY_WASTE       share of listed lights reaching no visible pixel: green 0% -> red 100%
// Reads the tile headers (offset, count, dropped) every tiler writes.
#include "gpu_shared.h"
layout(std140, binding = 0) uniform FrameBlock { GpuFrame uFrame; };
layout(std430, binding = 1) readonly buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };
layout(location = 0) uniform float uOpacity;
layout(location = 1) uniform float uScale;      // count: tile depth; saturation: max dropped
layout(location = 2) uniform int uGrid;         // draw tile borders
layout(location = 0) out vec4 oColor;

vec3 viridis(float t) {
    t = clamp(t, 0.0, 1.0);
    const vec3 c0 = vec3(0.2777, 0.0054, 0.3340), c1 = vec3(0.1050, 1.4046, 1.3845), c2 = vec3(-0.3309, 0.2148, 0.0950),
               c3 = vec3(-4.6342, -5.7991, -19.3324), c4 = vec3(6.2282, 14.1799, 56.6906), c5 = vec3(4.7763, -13.7451, -65.3530),
               c6 = vec3(-5.4355, 4.6459, 26.3124);
    return c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * (c5 + t * c6)))));
}

void main() {
    uint S = uFrame.viewport.z;
    uvec2 t = uvec2(gl_FragCoord.xy) / S;
    uvec4 h = tileHeaders[t.y * uFrame.viewport.w + t.x].data;
    vec4 c;
#if TL_OVERLAY_WASTE
    // Bound here: waste.comp's output, uvec4(wasted, listed, per mille, -).
    if (h.y == 0u) c = vec4(0.0);
    else c = vec4(mix(vec3(0.1, 0.8, 0.2), vec3(0.9, 0.1, 0.1), float(h.z) / 1000.0), 1.0);
#elif TL_OVERLAY_SATURATION
    if (h.z == 0u) c = vec4(0.0);
    else c = vec4(mix(vec3(1.0, 0.9, 0.1), vec3(0.9, 0.0, 0.0), clamp(float(h.z) / max(uScale, 1.0), 0.0, 1.0)), 1.0);
#else
    if (h.z > 0u) c = vec4(1.0);                              // over the cap: lights were dropped
    else if (h.y >= uFrame.counts.y) c = vec4(1.0, 0.0, 1.0, 1.0);   // exactly at the cap
    else if (h.y == 0u) c = vec4(0.0, 0.0, 0.0, 1.0);
    else c = vec4(viridis(float(h.y) / max(uScale, 1.0)), 1.0);
#endif
    uvec2 p = uvec2(gl_FragCoord.xy) % S;
    if (uGrid != 0 && (p.x == 0u || p.y == 0u)) c = vec4(0.0, 0.0, 0.0, max(c.a, 0.6));
    oColor = vec4(c.rgb, c.a * uOpacity);
}
