// gbuffer_pack.glsl: the G-buffer's encodings, shared by the geometry pass (write) and
// every pass that reads it (gbuffer_read.glsl).
//   normal: octahedral map of the unit sphere onto [-1,1]^2, stored * 0.5 + 0.5 in RG16 (unorm,
//   colour-renderable in core GL, unlike RG16_SNORM): ~3e-5 per component, far below what
//   pow(N.H, shininess) can show at 8 bits (RGBA16F xyz would give ~5e-4).
#ifndef TL_GBUFFER_PACK_GLSL
#define TL_GBUFFER_PACK_GLSL

vec2 tl_octWrap(vec2 v) {
    return (1.0 - abs(v.yx)) * vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0);
}

vec2 tl_octEncode(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 e = n.z >= 0.0 ? n.xy : tl_octWrap(n.xy);
    return e * 0.5 + 0.5;
}

vec3 tl_octDecode(vec2 f) {
    f = f * 2.0 - 1.0;
    vec3 n = vec3(f.x, f.y, 1.0 - abs(f.x) - abs(f.y));
    float t = clamp(-n.z, 0.0, 1.0);
    n.x += n.x >= 0.0 ? -t : t;
    n.y += n.y >= 0.0 ? -t : t;
    return normalize(n);
}

#endif
