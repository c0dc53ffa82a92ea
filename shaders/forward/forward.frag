#version 450 core
// forward.frag: brute-force forward shading, every fragment loops over every light.
// Slow on purpose: it is the ground truth every other renderer must match.
#include "shading.glsl"

layout(location = 0) out vec4 oColor;

void main() {
    Surface s = materialSurface();
    vec3 V = normalize(uFrame.cameraPos.xyz - s.position);
    vec3 c = shadeAmbient(s);
    uint n = uFrame.counts.x;
    for (uint i = 0u; i < n; ++i) c += shadeLight(lights[i], s, V);
    oColor = vec4(c, s.albedo.a);
}
