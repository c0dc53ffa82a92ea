#version 450 core
// tonemap.frag: resolved HDR -> exposure -> ACES (Narkowicz fit) -> sRGB encode.
// The encode is done here (not by GL_FRAMEBUFFER_SRGB) so PNGs and the window agree.
layout(binding = 4) uniform sampler2D uHdr;   // TL_TEX_HDR
layout(location = 0) uniform float uExposure;
in vec2 vUv;
layout(location = 0) out vec4 oColor;

vec3 aces(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}
vec3 srgbEncode(vec3 c) {
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
    vec3 hdr = texelFetch(uHdr, ivec2(gl_FragCoord.xy), 0).rgb;
    oColor = vec4(srgbEncode(aces(hdr * uExposure)), 1.0);
}
