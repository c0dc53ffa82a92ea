#version 450 core
// waste.comp: per tile, how many listed lights reach none of the tile's visible pixels
// (opaque depth; distance < radius). One workgroup per tile, lights in batches of 256 with
// a shared hit mask. Output per tile: uvec4(wasted, listed, wasted per mille, -).
// On demand only (--overlay waste): it costs pixels x listed lights.
#include "gpu_shared.h"
layout(local_size_x = 16, local_size_y = 16) in;
layout(std140, binding = 0) uniform FrameBlock { GpuFrame uFrame; };
layout(std430, binding = 0) readonly buffer LightBlock { GpuLight lights[]; };
layout(std430, binding = 1) readonly buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };
layout(std430, binding = 2) readonly buffer TileIndexBlock { uint tileIndices[]; };
layout(std430, binding = 7) writeonly buffer WasteBlock { uvec4 waste[]; };
#if TL_MSAA
layout(binding = 3) uniform sampler2DMS uDepth;   // sample 0
#else
layout(binding = 3) uniform sampler2D uDepth;
#endif
layout(location = 0) uniform mat4 uInvViewProj;

shared uint sHit[8];
shared uint sWasted;

void main() {
    uvec2 tile = gl_WorkGroupID.xy;
    uint S = uFrame.viewport.z;
    uint t = tile.y * uFrame.viewport.w + tile.x;
    uvec4 h = tileHeaders[t].data;
    if (gl_LocalInvocationIndex == 0u) sWasted = 0u;
    barrier();
    for (uint base = 0u; base < h.y; base += 256u) {
        if (gl_LocalInvocationIndex < 8u) sHit[gl_LocalInvocationIndex] = 0u;
        barrier();
        uint n = min(256u, h.y - base);
        for (uint py = gl_LocalInvocationID.y; py < S; py += 16u) {
            for (uint px = gl_LocalInvocationID.x; px < S; px += 16u) {
                ivec2 p = ivec2(tile * S + uvec2(px, py));
                if (p.x >= int(uFrame.viewport.x) || p.y >= int(uFrame.viewport.y)) continue;
                float d = texelFetch(uDepth, p, 0).r;
                if (d >= 1.0) continue;
                vec4 ndc = vec4((vec2(p) + 0.5) / vec2(uFrame.viewport.xy) * 2.0 - 1.0, d * 2.0 - 1.0, 1.0);
                vec4 w = uInvViewProj * ndc;
                vec3 P = w.xyz / w.w;
                for (uint i = 0u; i < n; ++i) {
                    vec4 L = lights[tileIndices[h.x + base + i]].posRadius;
                    vec3 dv = L.xyz - P;
                    if (dot(dv, dv) < L.w * L.w) atomicOr(sHit[i >> 5], 1u << (i & 31u));
                }
            }
        }
        barrier();
        if (gl_LocalInvocationIndex == 0u) {
            uint hits = 0u;
            for (int k = 0; k < 8; ++k) hits += uint(bitCount(sHit[k]));
            sWasted += n - hits;
        }
        barrier();
    }
    if (gl_LocalInvocationIndex == 0u) waste[t] = uvec4(sWasted, h.y, h.y > 0u ? sWasted * 1000u / h.y : 0u, 0u);
}
