#version 450 core
// light_volume.vert: the deferred lighting pass draws every light as a proxy sphere, instanced
// over the lights SSBO (instance i = light i). aPosition is a unit icosphere scaled so that
// its faces lie outside the unit sphere (DeferredRenderer builds it), so the proxy contains
// the light's whole sphere of influence: every sample the light can reach is covered.
#include "frame.glsl"

layout(location = 0) in vec3 aPosition;

out VsOut {            // material.glsl's block, unused by the lighting shader (see fullscreen.vert)
    vec3 worldPos;
    vec3 normal;
    vec4 tangent;
    vec2 uv;
} vOut;
flat out uint vLight;

void main() {
    vec4 L = lights[gl_InstanceID].posRadius;
    vec3 w = L.xyz + aPosition * L.w;
    vOut.worldPos = w;
    vOut.normal = vec3(0.0, 0.0, 1.0);
    vOut.tangent = vec4(1.0, 0.0, 0.0, 1.0);
    vOut.uv = vec2(0.0);
    vLight = uint(gl_InstanceID);
    gl_Position = uFrame.viewProj * vec4(w, 1.0);
}
