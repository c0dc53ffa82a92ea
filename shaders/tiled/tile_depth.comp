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
#include "tile_reduce.glsl"
#include "depth_samples.glsl"

shared uint sMask;

void main() {
#if TL_DEPTH_MSAA
    TileSamples ts = tileSamples(textureSamples(uDepthTex));
#else
    TileSamples ts = tileSamples(1);
#endif
    if (gl_LocalInvocationID.x == 0u) sMask = 0u;
    beginRangeReduce();
    uint lmin = TL_DEPTH_EMPTY, lmax = 0u;
    for (uint i = gl_LocalInvocationID.x; i < ts.count; i += TL_DEPTH_GROUP_SIZE) {
        int s;
        ivec2 p = tileSample(ts, i, s);
        vec2 w = sampleInterval(p, s, ts.samples);
        if (w.x > w.y) continue;
        lmin = min(lmin, floatBitsToUint(max(viewDistance(w.x), 0.0)));
        lmax = max(lmax, floatBitsToUint(max(viewDistance(w.y), 0.0)));
    }
    joinRange(lmin, lmax);
    bool empty = lmin > lmax;
    float zmin = uintBitsToFloat(lmin), zmax = uintBitsToFloat(lmax);
    if (uDepthMode == TL_DEPTHB_BITMASK && !empty) {
        uint mask = 0u;
        for (uint i = gl_LocalInvocationID.x; i < ts.count; i += TL_DEPTH_GROUP_SIZE) {
            int s;
            ivec2 p = tileSample(ts, i, s);
            vec2 w = sampleInterval(p, s, ts.samples);
            if (w.x > w.y) continue;
            mask |= cellSpanMask(depthCell(max(viewDistance(w.x), 0.0), zmin, zmax),
                                 depthCell(max(viewDistance(w.y), 0.0), zmin, zmax));
        }
        atomicOr(sMask, mask);
        barrier();
    }
    if (gl_LocalInvocationID.x == 0u) tileDepth[ts.tile] = tileDepthRecord(lmin, lmax, sMask);
}
