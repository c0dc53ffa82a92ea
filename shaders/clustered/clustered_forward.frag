#version 450 core
// clustered_forward.frag: clustered forward shading. The fragment finds its cluster from
// gl_FragCoord (screen tile) and its view distance (depth slice, cluster_common.glsl) and loops
// over that cluster's list only, with the shading model of every renderer — so where no cluster
// dropped a light, the image is the forward image. Opaque and transparent surfaces use the same
// lists: every cluster a transparent fragment reaches was marked by cluster_mark.frag.
#include "shading.glsl"
#include "cluster_common.glsl"

layout(std430, binding = 1) readonly buffer ClusterHeaderBlock { GpuTileHeader clusterHeaders[]; };
layout(std430, binding = 2) readonly buffer ClusterIndexBlock { uint clusterIndices[]; };

layout(location = 0) out vec4 oColor;

void main() {
    Surface s = materialSurface();
    vec3 V = normalize(uFrame.cameraPos.xyz - s.position);
    vec3 c = shadeAmbient(s);
    uvec2 tile = uvec2(gl_FragCoord.xy) / uFrame.viewport.z;
    uint t = tile.y * uFrame.viewport.w + tile.x;
    uvec4 h = clusterHeaders[clusterIndex(t, clusterSliceOf(viewDistance(gl_FragCoord.z)))].data;
    for (uint i = 0u; i < h.y; ++i) c += shadeLight(lights[clusterIndices[h.x + i]], s, V);
    oColor = vec4(c, s.albedo.a);
}
