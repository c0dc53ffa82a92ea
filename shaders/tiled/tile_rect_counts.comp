#version 450 core
// tile_rect_counts.comp: the ordered tiler with depth bounds off — turns tile_lights.comp's 2D
// difference grid of the light rects into each tile's exact light count, by two inclusive prefix
// sums: uRectAxis 0, one workgroup per tile row, in place along x; then uRectAxis 1, one
// workgroup per tile column, along y, written to tileCounts[] (the count pass's output, so
// unbounded lists skip their count pass and drop lists know when to stop). Sums are mod 2^32:
// the -1 entries wrap and every final count is the true, non-negative one.
#include "tile_cull_common.glsl"

layout(local_size_x = TL_RECT_SCAN_GROUP_SIZE) in;

layout(location = 12) uniform uint uRectAxis;   // TL_LOC_RECT_AXIS

layout(std430, binding = 13) buffer RectDiffBlock { uint rectDiff[]; };   // TL_SSBO_RECT_COUNTS
layout(std430, binding = 5) writeonly buffer TileCountBlock { uint tileCounts[]; };

shared uint sScan[TL_RECT_SCAN_GROUP_SIZE];

void main() {
    const uint N = TL_RECT_SCAN_GROUP_SIZE;
    uint lid = gl_LocalInvocationID.x;
    uint W = tilesX(), H = tilesY();
    bool cols = uRectAxis != 0u;
    uint len = cols ? H : W;
    uint line = gl_WorkGroupID.x;
    uint first = cols ? line : line * W;   // element k of the line: first + k * stride
    uint stride = cols ? W : 1u;
    uint chunk = (len + N - 1u) / N;
    uint k0 = min(lid * chunk, len), k1 = min(k0 + chunk, len);
    uint sum = 0u;
    for (uint k = k0; k < k1; ++k) sum += rectDiff[first + k * stride];
    sScan[lid] = sum;
    barrier();
    for (uint o = 1u; o < N; o <<= 1u) {
        uint v = lid >= o ? sScan[lid - o] : 0u;
        barrier();
        sScan[lid] += v;
        barrier();
    }
    uint acc = sScan[lid] - sum;   // exclusive prefix of this thread's chunk
    for (uint k = k0; k < k1; ++k) {
        uint i = first + k * stride;
        acc += rectDiff[i];
        if (cols) tileCounts[i] = acc;
        else rectDiff[i] = acc;
    }
}
