// shading.glsl: the one shading model of every renderer.
//   colour = ambient * albedo + sum over lights of
//            colour * intensity * att(d, r) * (albedo * N.L + specular * (N.H)^shininess)
//   att(d, r) = (1 - (d/r)^2)^2 for d < r, exactly 0 at and beyond the radius, so
//   culling by radius is exact and tiles can never show blocky edges.
// tests/gl/gl_forward_test.cpp evaluates the same formula on the CPU.
#ifndef TL_SHADING_GLSL
#define TL_SHADING_GLSL
#include "material.glsl"

float lightAttenuation(float d, float r) {
    float x = d / r;
    float a = max(1.0 - x * x, 0.0);
    return a * a;
}

vec3 shadeLight(GpuLight L, Surface s, vec3 V) {
    vec3 toL = L.posRadius.xyz - s.position;
    float d2 = dot(toL, toL);
    float r = L.posRadius.w;
    if (d2 >= r * r) return vec3(0.0);
    float d = sqrt(d2);
    vec3 l = toL / max(d, 1e-6);
    float ndl = max(dot(s.normal, l), 0.0);
    if (ndl <= 0.0) return vec3(0.0);
    vec3 h = normalize(l + V);
    float spec = s.specular * pow(max(dot(s.normal, h), 0.0), s.shininess);
    float att = lightAttenuation(d, r);
    return L.colorIntensity.rgb * (L.colorIntensity.w * att) * (s.albedo.rgb * ndl + vec3(spec));
}

vec3 shadeAmbient(Surface s) { return uFrame.ambient.rgb * s.albedo.rgb; }

#endif
