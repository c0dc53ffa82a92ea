#version 450 core
// scene.vert: every scene pass (depth pre-pass, shading, G-buffer) uses this one
// vertex shader, so depth is bit-identical between passes (invariant gl_Position).
#include "frame.glsl"

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec4 aTangent;
layout(location = 4) in mat4 aInstance;   // locations 4..7, divisor 1

out VsOut {
    vec3 worldPos;
    vec3 normal;
    vec4 tangent;
    vec2 uv;
} vOut;

invariant gl_Position;

void main() {
    vec4 world = aInstance * vec4(aPosition, 1.0);
    mat3 nrm = transpose(inverse(mat3(aInstance)));
    vOut.worldPos = world.xyz;
    vOut.normal = nrm * aNormal;
    vOut.tangent = vec4(mat3(aInstance) * aTangent.xyz, aTangent.w);
    vOut.uv = aUv;
    gl_Position = uFrame.viewProj * world;
}
