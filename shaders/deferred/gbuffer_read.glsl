// gbuffer_read.glsl: reading the G-buffer back into the shading model's Surface, for the
// deferred lighting passes, the MSAA edge mask and the tiled-deferred compute pass.
// Permutation: TL_GBUFFER_MS 1 reads multisample textures (texelFetch by sample), 0 single-sample.
// Position from depth: world = inverse(viewProj) * (ndc of the pixel centre, depth), with the
// inverse computed in double on the CPU (uniform TL_LOC_INV_VIEW_PROJ).
#ifndef TL_GBUFFER_READ_GLSL
#define TL_GBUFFER_READ_GLSL
#include "shading.glsl"
#include "gbuffer_pack.glsl"
#include "deferred_shared.h"

#ifndef TL_GBUFFER_MS
#define TL_GBUFFER_MS 0
#endif

// Units: TL_TEX_GBUFFER_ALBEDO_SPEC, _NORMAL, _DEPTH_SHININESS (deferred_shared.h).
#if TL_GBUFFER_MS
layout(binding = 5) uniform sampler2DMS uGAlbedoSpec;
layout(binding = 6) uniform sampler2DMS uGNormal;
layout(binding = 7) uniform sampler2DMS uGDepthShininess;
#define TL_GFETCH(tex, p, s) texelFetch(tex, p, s)
int gbufferSamples() { return textureSamples(uGDepthShininess); }
#else
layout(binding = 5) uniform sampler2D uGAlbedoSpec;
layout(binding = 6) uniform sampler2D uGNormal;
layout(binding = 7) uniform sampler2D uGDepthShininess;
#define TL_GFETCH(tex, p, s) texelFetch(tex, p, 0)
int gbufferSamples() { return 1; }
#endif

layout(location = 0) uniform mat4 uInvViewProj;   // TL_LOC_INV_VIEW_PROJ

struct GSample {
    vec4 albedoSpec;
    vec2 normal;
    vec2 depthShininess;
};

GSample gbufferFetch(ivec2 p, int s) {
    GSample g;
    g.albedoSpec = TL_GFETCH(uGAlbedoSpec, p, s);
    g.normal = TL_GFETCH(uGNormal, p, s).xy;
    g.depthShininess = TL_GFETCH(uGDepthShininess, p, s).xy;
    return g;
}

// The G-buffer is cleared to depth 1 (nothing drawn there: forward leaves the clear colour).
bool gbufferIsBackground(GSample g) { return g.depthShininess.x >= 1.0; }

// Bit-exact comparison: pixels whose samples all hold the same G-buffer value shade once, and
// that is then exactly what per-sample shading would give (Lauritzen 2010 uses thresholds; the
// exact test costs a few more edge pixels and never a wrong one).
bool gbufferEqual(GSample a, GSample b) {
    return a.albedoSpec == b.albedoSpec && a.normal == b.normal && a.depthShininess == b.depthShininess;
}

vec3 gbufferWorldPosition(vec2 windowXy, float depth) {
    vec2 vp = vec2(uFrame.viewport.xy);
    vec4 ndc = vec4(windowXy / vp * 2.0 - 1.0, depth * 2.0 - 1.0, 1.0);
    vec4 w = uInvViewProj * ndc;
    return w.xyz / w.w;
}

// The Surface forward's materialSurface() gave at pixel p (its centre) for the triangle that
// covers this sample. albedo.a is 1: only opaque and alpha-masked surfaces are in the G-buffer.
Surface gbufferSurface(GSample g, ivec2 p) {
    Surface s;
    s.position = gbufferWorldPosition(vec2(p) + 0.5, g.depthShininess.x);
    s.normal = tl_octDecode(g.normal);
    s.albedo = vec4(g.albedoSpec.rgb, 1.0);
    s.specular = g.albedoSpec.a;
    s.shininess = g.depthShininess.y;
    return s;
}

#endif
