#version 450 core
// transparent_range.frag: the depth range of the transparent surfaces, for their tile lists.
// Drawn over the transparent draws after the depth pre-pass, with the opaque depth test
// (LEQUAL, no depth writes: every fragment the transparent shading pass shades, and a few more)
// into an RG32F target blended with MAX: (d, -d) per sample, d = the view distance of the
// fragment's interpolated world position — the very position the shading pass lights, so a
// light that reaches a shaded transparent fragment has its depth interval over [min d, max d].
// tile_transparent_range.comp reduces it per tile. No alpha test: BLEND materials never
// discard, and a fragment more only widens the range.
// Also marks the log-depth cells (log_cells.glsl) the fragment's depth spans over its pixel
// (d +- fwidth(d), which covers its samples too) in its tile's word of transparentCells.
#include "material.glsl"
#include "log_cells.glsl"

layout(location = 0) out vec2 oRange;

layout(std430, binding = 14) buffer TransparentCellsBlock { uint transparentCells[]; };   // TL_SSBO_TRANSPARENT_CELLS

void main() {
    float d = -(uFrame.view * vec4(vIn.worldPos, 1.0)).z;
    oRange = vec2(d, -d);
    float e = fwidth(d) + 1e-3 * abs(d);
    uint m = logCellMask(d - e, d + e);
    uvec2 tile = uvec2(gl_FragCoord.xy) / uFrame.viewport.z;
    uint t = tile.y * uFrame.viewport.w + tile.x;
    if ((transparentCells[t] & m) != m) atomicOr(transparentCells[t], m);   // (most fragments find their bits set)
}
