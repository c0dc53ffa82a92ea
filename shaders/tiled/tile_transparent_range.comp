#version 450 core
// tile_transparent_range.comp: per tile, the view-distance range of the transparent fragments
// (transparent_range.frag's MAX-blended (d, -d) target, every sample with MSAA,
// TL_RANGE_MSAA=1), written as the tile-depth record the cull's minmax test reads:
// uvec4(floatBits(zmin), floatBits(zmax), all cells, 0); a tile without transparent fragments
// gets the empty range, so its transparent list is empty. Replaces [near, opaque zmax] for the
// transparent lists: a banner in front of a far wall no longer collects every light between
// the eye and the wall.
#include "tile_cull_common.glsl"

layout(local_size_x = TL_DEPTH_GROUP_SIZE) in;

#if TL_RANGE_MSAA
layout(binding = 3) uniform sampler2DMS uRangeTex;   // TL_TEX_DEPTH (the range target)
#else
layout(binding = 3) uniform sampler2D uRangeTex;
#endif

shared uint sMin, sMax;

void main() {
    const uint N = TL_DEPTH_GROUP_SIZE;
    uint lid = gl_LocalInvocationID.x;
    uvec2 tile = gl_WorkGroupID.xy;
    uint t = tile.y * tilesX() + tile.x;
    int S = int(uFrame.viewport.z);
    ivec2 p0 = ivec2(tile) * S;
    ivec2 size = min(p0 + ivec2(S), ivec2(uFrame.viewport.xy)) - p0;
#if TL_RANGE_MSAA
    int samples = textureSamples(uRangeTex);
#else
    int samples = 1;
#endif
    uint n = uint(size.x * size.y * samples);
    if (lid == 0u) {
        sMin = TL_DEPTH_EMPTY;
        sMax = 0u;
    }
    barrier();
    uint lmin = TL_DEPTH_EMPTY, lmax = 0u;
    for (uint i = lid; i < n; i += N) {
        int s = int(i) % samples, px = int(i) / samples;
        ivec2 p = p0 + ivec2(px % size.x, px / size.x);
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
    atomicMin(sMin, lmin);
    atomicMax(sMax, lmax);
    barrier();
    if (lid == 0u) {
        bool empty = sMin > sMax;
        tileDepth[t] = empty ? uvec4(TL_DEPTH_EMPTY, TL_DEPTH_EMPTY | 0x80000000u, 0u, 0u)
                             : uvec4(sMin, sMax, 0xffffffffu, 0u);
    }
}
