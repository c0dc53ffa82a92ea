#version 450 core
// tile_transparent_range.comp: per tile, the view-distance range of the transparent fragments
// (transparent_range.frag's MAX-blended (d, -d) target, every sample with MSAA,
// TL_RANGE_MSAA=1), written as the tile-depth record the cull's minmax test reads:
// uvec4(floatBits(zmin), floatBits(zmax), all cells, 0); a tile without transparent fragments
// gets the empty range, so its transparent list is empty. Replaces [near, opaque zmax] for the
// transparent lists: a banner in front of a far wall no longer collects every light between
// the eye and the wall.
#include "tile_cull_common.glsl"
#include "tile_reduce.glsl"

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
    if (gl_LocalInvocationID.x == 0u) tileDepth[ts.tile] = tileDepthRecord(lmin, lmax, 0xffffffffu);
}
