#version 450 core
// cluster_lights.comp: once per light (one thread each), what every tile's cull would otherwise
// recompute: its tile rect (the shared bounds maths, tile_cull_common.glsl) and slice range
// (padded view-depth interval, cluster_common.glsl), packed in a uvec4:
//   x = tx0 | ty0 << 16, y = tx1 | ty1 << 16, z = k0 | k1 << 8, w = 1 (visible) / 0 (culled)
// An off-screen light gets an empty rect (tx0 > tx1). cluster_cull.comp then stages these records
// and tests a light against its tile with four integer compares, so the per-tile cost is a read
// and a compare per light instead of the sphere projection.
#include "tile_cull_common.glsl"
#include "cluster_common.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 12) writeonly buffer ClusterLightBlock { uvec4 lightRecords[]; };

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (id >= uFrame.counts.x) return;
    vec4 L = lights[id].posRadius;
    bool visible;
    vec4 rect;
    vec3 c;
    ivec4 r = lightTileRect(L, visible, rect, c);
    uvec4 rec = uvec4(1u, 0u, 0u, visible ? 1u : 0u);   // empty: tx0 = 1 > tx1 = 0
    if (r.x <= r.z && r.y <= r.w) {
        float d = -c.z;
        float pad = TL_DEPTH_PAD * (abs(d) + L.w);
        uint k0 = clusterSliceOf(d - L.w - pad), k1 = clusterSliceOf(d + L.w + pad);
        rec.x = uint(r.x) | (uint(r.y) << 16u);
        rec.y = uint(r.z) | (uint(r.w) << 16u);
        rec.z = k0 | (k1 << 8u);
    }
    lightRecords[id] = rec;
}
