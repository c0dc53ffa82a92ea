#version 450 core
// tiled_forward.frag: tiled forward shading. The fragment finds its tile from
// gl_FragCoord and loops over that tile's light list only (tile_lists.glsl), with the
// same shading model as forward.frag — so where no tile dropped a light, the image is
// the forward image.
#include "shading.glsl"
#include "tile_lists.glsl"

layout(location = 0) out vec4 oColor;

void main() {
    Surface s = materialSurface();
    vec3 V = normalize(uFrame.cameraPos.xyz - s.position);
    vec3 c = shadeAmbient(s);
    TileRef t = tileRef(tileOfFragment(gl_FragCoord.xy));
    for (uint i = 0u; i < t.count; ++i) c += shadeLight(lights[tileLight(t, i)], s, V);
    oColor = vec4(c, s.albedo.a);
}
