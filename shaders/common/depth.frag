#version 450 core
// depth.frag: depth pre-pass. Writes nothing but depth; alpha-masked surfaces discard
// here exactly as they do in the shading pass.
#include "material.glsl"

void main() {
    materialAlphaTest(materialAlbedo().a);
}
