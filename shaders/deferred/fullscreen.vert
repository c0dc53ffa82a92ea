#version 450 core
// fullscreen.vert (deferred): one triangle over the viewport, no vertex buffer, for the ambient
// and MSAA edge-mask passes. It also writes material.glsl's VsOut block (unused downstream)
// so programs whose fragment shader includes shading.glsl link on every driver.
out VsOut {
    vec3 worldPos;
    vec3 normal;
    vec4 tangent;
    vec2 uv;
} vOut;

void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    vOut.worldPos = vec3(0.0);
    vOut.normal = vec3(0.0, 0.0, 1.0);
    vOut.tangent = vec4(1.0, 0.0, 0.0, 1.0);
    vOut.uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
