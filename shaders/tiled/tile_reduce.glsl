// tile_reduce.glsl: the skeleton both per-tile range reductions share (tile_depth.comp: the
// opaque depth bounds; tile_transparent_range.comp: the transparent fragments' range). One
// workgroup of TL_DEPTH_GROUP_SIZE threads per tile walks every sample of the tile's real pixels
// (partial tiles at the right and top edges included) and reduces the min and max view distance
// in shared memory as float bits (bits of positive floats order as uints). Needs
// tile_cull_common.glsl.
#ifndef TL_TILE_REDUCE_GLSL
#define TL_TILE_REDUCE_GLSL

layout(local_size_x = TL_DEPTH_GROUP_SIZE) in;

shared uint sMin, sMax;

struct TileSamples {
    uint tile;      // tile index (ty * tilesX + tx)
    ivec2 origin;   // its bottom-left pixel
    ivec2 size;     // its real pixels
    int samples;    // per pixel
    uint count;     // size.x * size.y * samples
};

TileSamples tileSamples(int samples) {
    TileSamples ts;
    uvec2 tile = gl_WorkGroupID.xy;
    ts.tile = tile.y * tilesX() + tile.x;
    int S = int(uFrame.viewport.z);
    ts.origin = ivec2(tile) * S;
    ts.size = min(ts.origin + ivec2(S), ivec2(uFrame.viewport.xy)) - ts.origin;
    ts.samples = samples;
    ts.count = uint(ts.size.x * ts.size.y * samples);
    return ts;
}

// The pixel of the tile's i-th sample (0 <= i < count); s = its sample index.
ivec2 tileSample(TileSamples ts, uint i, out int s) {
    s = int(i) % ts.samples;
    int px = int(i) / ts.samples;
    return ts.origin + ivec2(px % ts.size.x, px / ts.size.x);
}

// Before the sweep: the empty range (ends with a barrier, so thread 0 may set more shared
// state just before the call).
void beginRangeReduce() {
    if (gl_LocalInvocationID.x == 0u) {
        sMin = TL_DEPTH_EMPTY;
        sMax = 0u;
    }
    barrier();
}

// After the sweep: the workgroup's range from each thread's (lmin, lmax), in every thread.
void joinRange(inout uint lmin, inout uint lmax) {
    atomicMin(sMin, lmin);
    atomicMax(sMax, lmax);
    barrier();
    lmin = sMin;
    lmax = sMax;
}

// The tile-depth record the cull's minmax / bitmask tests read; zmin > zmax: no geometry, the
// empty range.
uvec4 tileDepthRecord(uint zmin, uint zmax, uint mask) {
    return zmin > zmax ? uvec4(TL_DEPTH_EMPTY, TL_DEPTH_EMPTY | 0x80000000u, 0u, 0u) : uvec4(zmin, zmax, mask, 0u);
}

#endif
