// material.glsl: surface inputs of the one shading model (base colour, alpha test,
// normal map). Shared by the depth pre-pass and every shading pass.
#ifndef TL_MATERIAL_GLSL
#define TL_MATERIAL_GLSL
#include "frame.glsl"

layout(binding = 0) uniform sampler2D uBaseColorTex;   // TL_TEX_BASE_COLOR, sRGB
layout(binding = 1) uniform sampler2D uNormalTex;      // TL_TEX_NORMAL, linear

in VsOut {
    vec3 worldPos;
    vec3 normal;
    vec4 tangent;
    vec2 uv;
} vIn;

struct Surface {
    vec3 position;
    vec3 normal;
    vec4 albedo;     // linear rgb, alpha
    float specular;
    float shininess;
};

vec4 materialAlbedo() {
    vec4 c = uDraw.baseColor;
    if ((uDraw.flags.x & TL_DRAW_HAS_BASE_TEX) != 0u) c *= texture(uBaseColorTex, vIn.uv);
    return c;
}

// Alpha test for MASK materials; call first in every pass.
void materialAlphaTest(float alpha) {
    if ((uDraw.flags.x & TL_DRAW_ALPHA_MASK) != 0u && alpha < uDraw.material.z) discard;
}

Surface materialSurface() {
    Surface s;
    s.albedo = materialAlbedo();
    materialAlphaTest(s.albedo.a);
    vec3 n = normalize(vIn.normal);
    if (!gl_FrontFacing) n = -n;
    if ((uDraw.flags.x & TL_DRAW_HAS_NORMAL_TEX) != 0u) {
        vec3 t = vIn.tangent.xyz - n * dot(n, vIn.tangent.xyz);
        float tl = length(t);
        if (tl > 1e-6) {
            t /= tl;
            vec3 b = cross(n, t) * (vIn.tangent.w < 0.0 ? -1.0 : 1.0);
            vec3 m = texture(uNormalTex, vIn.uv).xyz * 2.0 - 1.0;
            m.xy *= uDraw.material.w;
            n = normalize(t * m.x + b * m.y + n * m.z);
        }
    }
    s.position = vIn.worldPos;
    s.normal = n;
    s.specular = uDraw.material.x;
    s.shininess = uDraw.material.y;
    return s;
}

#endif
