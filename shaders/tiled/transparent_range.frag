#version 450 core
// transparent_range.frag: the depth range of the transparent surfaces, for their tile lists.
// Drawn over the transparent draws after the depth pre-pass, with the opaque depth test
// (LEQUAL, no depth writes: every fragment the transparent shading pass shades, and a few more)
// into an RG32F target blended with MAX: (d, -d) per sample, d = the view distance of the
// fragment's interpolated world position — the very position the shading pass lights, so a
// light that reaches a shaded transparent fragment has its depth interval over [min d, max d].
// tile_transparent_range.comp reduces it per tile. No alpha test: BLEND materials never
// discard, and a fragment more only widens the range.
#include "material.glsl"

layout(location = 0) out vec2 oRange;

void main() {
    float d = -(uFrame.view * vec4(vIn.worldPos, 1.0)).z;
    oRange = vec2(d, -d);
}
