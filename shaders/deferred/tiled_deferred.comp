#version 450 core
// tiled_deferred.comp: tiled deferred shading in one compute pass (Andersson 2009, Lauritzen
// 2010). One 16 x 16 workgroup per 16 x 16 pixel tile:
//   1. each thread reads its pixel's G-buffer samples, rebuilds their Surfaces and folds their
//      depths into the tile's min/max (shared memory atomics on the float bits: depths are in
//      [0,1], so the unsigned order is the float order);
//   2. the tile's candidates (tiled-gpu's unbounded list for this 16 px tile, ascending ids; all
//      lights where that list ran past its capacity) go by in batches of 256: each thread tests one
//      light — sphere vs the tile's
//      frustum (the 4 side planes of its pixel rect + near/far, tl_sphereIntersectsPixelRect,
//      conservative) and vs the tile's [min, max] view depth slab — and appends hits to a shared
//      list; then every thread shades its samples with the batch's hits. Batches make the list
//      unbounded: no light is ever dropped, so the image equals forward;
//   3. each thread writes its samples into the hdr colour (rgba16f image; image2DMS at MSAA).
//      MSAA: a pixel whose samples are all equal (gbufferEqual) is shaded once, others per
//      sample (the edge test of edge_mask.frag, done in registers). Background samples are not
//      written (they keep the clear colour, as in forward).
// Permutation: TL_GBUFFER_MS.
#include "light_bounds.h"
#include "frame.glsl"
#include "deferred_shared.h"
// shading.glsl includes material.glsl, written for fragment shaders: it declares the vertex-stage
// input block VsOut, and its (here uncalled) materialSurface() uses discard and gl_FrontFacing —
// all errors in a compute shader even when unused. For that one include, `in` reads `uniform`
// (VsOut becomes an unused, inactive uniform block), `discard` reads `return` (its one use is in
// a void function) and gl_FrontFacing reads true. Headers with `in` parameters (light_bounds.h)
// are included above, so their `in`s were expanded before these #defines.
#define in uniform
#define discard return
#define gl_FrontFacing true
#include "gbuffer_read.glsl"
#undef gl_FrontFacing
#undef discard
#undef in

layout(local_size_x = 16, local_size_y = 16) in;   // TL_DEFERRED_TILE

#if TL_GBUFFER_MS
layout(binding = 0, rgba16f) uniform writeonly image2DMS uHdr;   // TL_IMG_HDR
#define TL_MAX_SAMPLES 8
#else
layout(binding = 0, rgba16f) uniform writeonly image2D uHdr;
#define TL_MAX_SAMPLES 1
#endif

const uint N = 256u;            // threads per group = lights per batch
const uint DEPTH_INIT = 0x7f800000u;   // +inf bits

layout(std430, binding = 1) readonly buffer TileHeaderBlock { GpuTileHeader tileHeaders[]; };   // TL_SSBO_TILE_HEADERS
layout(std430, binding = 2) readonly buffer TileIndexBlock { uint tileIndices[]; };              // TL_SSBO_TILE_INDICES

shared uint sDepthMin;
shared uint sDepthMax;
shared uint sCount;
shared uint sList[N];

void main() {
    uint lid = gl_LocalInvocationIndex;
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    uvec2 vpU = uFrame.viewport.xy;
    vec2 vp = vec2(vpU);
    bool inside = uint(p.x) < vpU.x && uint(p.y) < vpU.y;
    if (lid == 0u) {
        sDepthMin = DEPTH_INIT;
        sDepthMax = 0u;
        sCount = 0u;
    }
    barrier();

    // 1. Samples of this pixel.
    int ns = gbufferSamples();
    Surface surf[TL_MAX_SAMPLES];
    vec3 viewDir[TL_MAX_SAMPLES];
    vec3 acc[TL_MAX_SAMPLES];
    bool geo[TL_MAX_SAMPLES];
    int nShade = 0;          // 1: all samples equal, shade sample 0 for all; ns: per sample
    if (inside) {
        GSample g0 = gbufferFetch(p, 0);
        bool same = true;
        for (int k = 1; k < ns; ++k)
            if (!gbufferEqual(g0, gbufferFetch(p, k))) same = false;
        nShade = same ? 1 : ns;
        for (int k = 0; k < nShade; ++k) {
            GSample g = k == 0 ? g0 : gbufferFetch(p, k);
            geo[k] = !gbufferIsBackground(g);
            acc[k] = vec3(0.0);
            if (geo[k]) {
                surf[k] = gbufferSurface(g, p);
                viewDir[k] = normalize(uFrame.cameraPos.xyz - surf[k].position);
                acc[k] = shadeAmbient(surf[k]);
                atomicMin(sDepthMin, floatBitsToUint(g.depthShininess.x));
                atomicMax(sDepthMax, floatBitsToUint(g.depthShininess.x));
            }
        }
    }
    barrier();

    // Tile bounds: view depth d = -z of the min/max window depth (GL perspective:
    // d = P[3][2] / (ndc.z + P[2][2])), pixel rect of the tile.
    bool tileHasGeometry = sDepthMax != 0u || sDepthMin != DEPTH_INIT;
    float zn0 = uintBitsToFloat(sDepthMin) * 2.0 - 1.0;
    float zn1 = uintBitsToFloat(sDepthMax) * 2.0 - 1.0;
    float dMin = uFrame.proj[3][2] / (zn0 + uFrame.proj[2][2]);
    float dMax = uFrame.proj[3][2] / (zn1 + uFrame.proj[2][2]);
    // A little slack: the slab test must never lose a light by rounding (a false positive
    // costs only time, shadeLight() is exactly 0 outside the radius).
    dMin = dMin * (1.0 - 1e-4) - 1e-4;
    dMax = dMax * (1.0 + 1e-4) + 1e-4;
    vec4 tileRect = tl_tilePixelRect(gl_WorkGroupID.x, gl_WorkGroupID.y, TL_DEFERRED_TILE, vp);

    // 2. Cull and shade, a batch of N lights at a time.
    uvec4 h = tileHeaders[gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x].data;
    bool fromList = h.z == 0u;   // complete list (else: past the capacity, test all lights)
    uint lightCount = !tileHasGeometry ? 0u : fromList ? h.y : uFrame.counts.x;
    for (uint b = 0u; b < lightCount; b += N) {
        uint k = b + lid;
        if (k < lightCount) {
            uint id = fromList ? tileIndices[h.x + k] : k;
            vec4 L = lights[id].posRadius;
            vec3 c = (uFrame.view * vec4(L.xyz, 1.0)).xyz;
            float r = L.w * (1.0 + 1e-4) + 1e-4;
            float d = -c.z;
            bool hit = d + r >= dMin && d - r <= dMax &&
                       tl_sphereIntersectsPixelRect(c, r, uFrame.proj, vp, tileRect);
            if (hit) sList[atomicAdd(sCount, 1u)] = id;
        }
        barrier();
        uint n = sCount;
        for (uint i = 0u; i < n; ++i) {
            GpuLight L = lights[sList[i]];
            for (int k = 0; k < nShade; ++k)
                if (geo[k]) acc[k] += shadeLight(L, surf[k], viewDir[k]);
        }
        barrier();
        if (lid == 0u) sCount = 0u;
        barrier();
    }

    // 3. Write.
    if (!inside) return;
#if TL_GBUFFER_MS
    for (int k = 0; k < ns; ++k) {
        int src = nShade == 1 ? 0 : k;
        if (geo[src]) imageStore(uHdr, p, k, vec4(acc[src], 1.0));
    }
#else
    if (geo[0]) imageStore(uHdr, p, vec4(acc[0], 1.0));
#endif
}
