#version 450 core
// tile_depth.comp: per-tile depth bounds for --depth-bounds minmax|bitmask. One workgroup per
// tile reads every depth sample of its pixels (each sample of the sampler2DMS with MSAA,
// TL_DEPTH_MSAA=1), skips the cleared value 1.0 (no geometry), turns the rest into view
// distance and reduces min and max in shared memory (float bits of positive floats order as
// uints). uDepthMode == TL_DEPTHB_BITMASK: a second sweep sets bit depthCell(d) of a 32-bit
// geometry mask per sample. Writes tileDepth[t] = (zmin, zmax, mask, 0); a tile without
// geometry gets (FLT_MAX, -FLT_MAX): an empty range.
// MSAA: the shading pass evaluates each fragment at the pixel centre, which for a partly
// covered pixel is the triangle's plane extrapolated off the samples. Each sample therefore
// stands for the window-depth interval d +- 0.75 * g, g = the largest depth step to the same
// sample of the 4 neighbour pixels and to the pixel's other samples (covered ones): a local
// bound on the plane's slope. A heuristic (a sub-pixel sliver's slope is not in the depth
// buffer), it only widens ranges, and single-sampled targets need none of it.
#include "tile_cull_common.glsl"

layout(local_size_x = TL_DEPTH_GROUP_SIZE) in;

#if TL_DEPTH_MSAA
layout(binding = 3) uniform sampler2DMS uDepthTex;   // TL_TEX_DEPTH
#else
layout(binding = 3) uniform sampler2D uDepthTex;     // TL_TEX_DEPTH
#endif

shared uint sMin, sMax, sMask;

// View distance of a window depth (OpenGL NDC z in [-1, 1]): -z = P32 / (ndc + P22).
float viewDistance(float depth) {
    float ndc = depth * 2.0 - 1.0;
    return uFrame.proj[3][2] / (ndc + uFrame.proj[2][2]);
}

float fetchDepth(ivec2 p, int s) {
#if TL_DEPTH_MSAA
    return texelFetch(uDepthTex, p, s).r;
#else
    return texelFetch(uDepthTex, p, 0).r;
#endif
}

// The window-depth interval sample s of pixel p stands for (see the top); x > y: no geometry.
vec2 sampleInterval(ivec2 p, int s, int samples) {
    float d = fetchDepth(p, s);
    if (d >= 1.0) return vec2(1.0, 0.0);
#if TL_DEPTH_MSAA
    float g = 0.0;
    ivec2 vp = ivec2(uFrame.viewport.xy);
    const ivec2 nb[4] = ivec2[4](ivec2(-1, 0), ivec2(1, 0), ivec2(0, -1), ivec2(0, 1));
    for (int k = 0; k < 4; ++k) {
        ivec2 q = p + nb[k];
        if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, vp))) continue;
        float e = fetchDepth(q, s);
        if (e < 1.0) g = max(g, abs(e - d));
    }
    for (int k = 0; k < samples; ++k) {
        float e = fetchDepth(p, k);
        if (e < 1.0) g = max(g, abs(e - d));
    }
    return vec2(max(d - 0.75 * g, 0.0), min(d + 0.75 * g, 1.0));
#else
    return vec2(d);
#endif
}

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
