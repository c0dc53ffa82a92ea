#version 450 core
// tile_depth.comp: per-tile depth bounds for --depth-bounds minmax|bitmask. One workgroup per
// tile reads every depth sample of its pixels (each sample of the sampler2DMS with MSAA,
// TL_DEPTH_MSAA=1), skips the cleared value 1.0 (no geometry), turns the rest into view
// distance and reduces min and max in shared memory (float bits of positive floats order as
// uints). uDepthMode == TL_DEPTHB_BITMASK: a second sweep sets bit depthCell(d) of a 32-bit
// geometry mask per sample. Writes tileDepth[t] = (zmin, zmax, mask, 0); a tile without
// geometry gets (FLT_MAX, -FLT_MAX): an empty range.
// MSAA: see depth_samples.glsl (each sample stands for a small window-depth interval).
#include "tile_cull_common.glsl"

layout(local_size_x = TL_DEPTH_GROUP_SIZE) in;

#include "depth_samples.glsl"

shared uint sMin, sMax, sMask;

void main() {
    const uint N = TL_DEPTH_GROUP_SIZE;
    uint lid = gl_LocalInvocationID.x;
    uvec2 tile = gl_WorkGroupID.xy;
    uint t = tile.y * tilesX() + tile.x;
    int S = int(uFrame.viewport.z);
    ivec2 p0 = ivec2(tile) * S;
    ivec2 size = min(p0 + ivec2(S), ivec2(uFrame.viewport.xy)) - p0;
#if TL_DEPTH_MSAA
    int samples = textureSamples(uDepthTex);
#else
    int samples = 1;
#endif
    uint n = uint(size.x * size.y * samples);
    if (lid == 0u) {
        sMin = TL_DEPTH_EMPTY;
        sMax = 0u;
        sMask = 0u;
    }
    barrier();
    uint lmin = TL_DEPTH_EMPTY, lmax = 0u;
    for (uint i = lid; i < n; i += N) {
        int s = int(i) % samples, px = int(i) / samples;
        vec2 w = sampleInterval(p0 + ivec2(px % size.x, px / size.x), s, samples);
        if (w.x > w.y) continue;
        lmin = min(lmin, floatBitsToUint(max(viewDistance(w.x), 0.0)));
        lmax = max(lmax, floatBitsToUint(max(viewDistance(w.y), 0.0)));
    }
    atomicMin(sMin, lmin);
    atomicMax(sMax, lmax);
    barrier();
    bool empty = sMin > sMax;
    float zmin = uintBitsToFloat(sMin), zmax = uintBitsToFloat(sMax);
    if (uDepthMode == TL_DEPTHB_BITMASK && !empty) {
        uint mask = 0u;
        for (uint i = lid; i < n; i += N) {
            int s = int(i) % samples, px = int(i) / samples;
            vec2 w = sampleInterval(p0 + ivec2(px % size.x, px / size.x), s, samples);
            if (w.x > w.y) continue;
            mask |= cellSpanMask(depthCell(max(viewDistance(w.x), 0.0), zmin, zmax),
                                 depthCell(max(viewDistance(w.y), 0.0), zmin, zmax));
        }
        atomicOr(sMask, mask);
        barrier();
    }
    if (lid == 0u) {
        tileDepth[t] = empty ? uvec4(TL_DEPTH_EMPTY, TL_DEPTH_EMPTY | 0x80000000u, 0u, 0u)
                             : uvec4(sMin, sMax, sMask, 0u);
    }
}
