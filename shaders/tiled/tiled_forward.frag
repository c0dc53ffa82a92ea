#version 450 core
// tiled_forward.frag: tiled forward shading. The fragment finds its tile from
// gl_FragCoord and loops over that tile's light list only (tile_lists.glsl), with the
// same shading model as forward.frag — so where no tile dropped a light, the image is
// the forward image.
// TL_OVERFLOW_ALL_LIGHTS (tiled-deferred's transparent pass: its lists are unbounded candidate
// lists): a tile whose list ran past the list capacity (dropped > 0) loops over all lights
// instead, so no light is lost there.
#include "shading.glsl"
#include "tile_lists.glsl"
// TL_TRANSPARENT_LAYER (tiled-deferred, MSAA 1): a fragment that is its pixel's front-most
// transparent one (the layer GBuffer::transparentLayerPass drew: same vertex shader, same depth)
// takes the colour the compute pass shaded for it, and only the fragments behind loop here.
#ifndef TL_OVERFLOW_ALL_LIGHTS
#define TL_OVERFLOW_ALL_LIGHTS 0
#endif
#ifndef TL_TRANSPARENT_LAYER
#define TL_TRANSPARENT_LAYER 0
#endif
#if TL_TRANSPARENT_LAYER
layout(binding = 8) uniform sampler2D uLayerDepth;   // TL_TEX_LAYER_DEPTH
layout(binding = 9) uniform sampler2D uLayerLit;     // TL_TEX_LAYER_LIT
#endif

layout(location = 0) out vec4 oColor;

void main() {
    Surface s = materialSurface();
#if TL_TRANSPARENT_LAYER
    ivec2 px = ivec2(gl_FragCoord.xy);
    if (texelFetch(uLayerDepth, px, 0).x == gl_FragCoord.z) {
        oColor = vec4(texelFetch(uLayerLit, px, 0).rgb, s.albedo.a);
        return;
    }
#endif
    vec3 V = normalize(uFrame.cameraPos.xyz - s.position);
    vec3 c = shadeAmbient(s);
    TileRef t = tileRef(tileOfFragment(gl_FragCoord.xy));
#if TL_OVERFLOW_ALL_LIGHTS
    if (t.dropped != 0u) {
        for (uint i = 0u; i < uFrame.counts.x; ++i) c += shadeLight(lights[i], s, V);
        oColor = vec4(c, s.albedo.a);
        return;
    }
#endif
    for (uint i = 0u; i < t.count; ++i) c += shadeLight(lights[tileLight(t, i)], s, V);
    oColor = vec4(c, s.albedo.a);
}
