#version 450 core
// tile_transparent_range.comp: per tile, the view-distance range of the transparent fragments
// (transparent_range.frag's MAX-blended (d, -d) target, every sample with MSAA,
// TL_RANGE_MSAA=1), written as the tile-depth record the cull's bitmask test reads:
// uvec4(floatBits(zmin), floatBits(zmax), 32-cell mask, 0) -- the mask from the log-depth cells
// transparent_range.frag marked (log_cells.glsl), tested like --depth-bounds bitmask; a tile without transparent fragments
// gets the empty range, so its transparent list is empty. Replaces [near, opaque zmax] for the
// transparent lists: a banner in front of a far wall no longer collects every light between
// the eye and the wall.
#include "tile_cull_common.glsl"
#include "tile_reduce.glsl"
#include "log_cells.glsl"

layout(std430, binding = 14) readonly buffer TransparentCellsBlock { uint transparentCells[]; };   // TL_SSBO_TRANSPARENT_CELLS

#if TL_RANGE_MSAA
layout(binding = 3) uniform sampler2DMS uRangeTex;   // TL_TEX_DEPTH (the range target)
#else
layout(binding = 3) uniform sampler2D uRangeTex;
#endif

void main() {
#if TL_RANGE_MSAA
    TileSamples ts = tileSamples(textureSamples(uRangeTex));
#else
    TileSamples ts = tileSamples(1);
#endif
    beginRangeReduce();
    uint lmin = TL_DEPTH_EMPTY, lmax = 0u;
    for (uint i = gl_LocalInvocationID.x; i < ts.count; i += TL_DEPTH_GROUP_SIZE) {
        int s;
        ivec2 p = tileSample(ts, i, s);
#if TL_RANGE_MSAA
        vec2 v = texelFetch(uRangeTex, p, s).rg;
#else
        vec2 v = texelFetch(uRangeTex, p, 0).rg;
#endif
        if (!(v.x >= -v.y) || v.x < -1e37) continue;   // cleared: no transparent fragment here
        // (d > 0 in front of the eye; a fragment at the near plane may round to just below)
        lmin = min(lmin, floatBitsToUint(max(-v.y, 0.0)));
        lmax = max(lmax, floatBitsToUint(max(v.x, 0.0)));
    }
    joinRange(lmin, lmax);
    if (gl_LocalInvocationID.x != 0u) return;
    // The tile's marked log cells as its 32-cell mask over [zmin, zmax].
    float zmin = uintBitsToFloat(lmin), zmax = uintBitsToFloat(lmax);
    uint cells = transparentCells[ts.tile], mask = 0u;
    for (uint k = 0u; k < TL_LOG_CELLS && lmin <= lmax; ++k) {
        if ((cells & (1u << k)) == 0u) continue;
        vec2 iv = logCellInterval(k);
        if (iv.y < zmin || iv.x > zmax) continue;
        mask |= cellSpanMask(depthCell(max(iv.x, zmin), zmin, zmax), depthCell(min(iv.y, zmax), zmin, zmax));
    }
    // (no cell marked but a range: a fragment the marking missed -- keep the whole range)
    tileDepth[ts.tile] = tileDepthRecord(lmin, lmax, mask != 0u ? mask : 0xffffffffu);
}
