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
#ifndef TL_OVERFLOW_ALL_LIGHTS
#define TL_OVERFLOW_ALL_LIGHTS 0
#endif

layout(location = 0) out vec4 oColor;

void main() {
    Surface s = materialSurface();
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
