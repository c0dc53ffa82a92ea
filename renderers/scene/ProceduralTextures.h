// ProceduralTextures: small generated RGBA8 images for the procedural scenes (deterministic,
// integer/float arithmetic only). Colour images are sRGB, normal maps linear (srgb = false).
#pragma once
#include <cstdint>

#include "SceneData.h"

namespace tl {

// Tileable value noise in [0,1) on a `period` x `period` lattice, sampled at (x, y) in lattice units.
float tileNoise(float x, float y, int period, uint64_t seed);

struct BlockPattern {
    int size = 256;       // image width = height
    int columns = 2;      // blocks per row
    int rows = 4;         // rows of blocks
    bool staggered = true;
    int mortarPx = 4;
    uint64_t seed = 1;
};

Image makeBlockColor(const char* name, const BlockPattern& pattern, const glm::vec3& stone,
                     const glm::vec3& mortar);
Image makeBlockNormal(const char* name, const BlockPattern& pattern, float strength);
Image makeClothColor(const char* name, int size);     // light woven pattern with a border stripe
Image makeGrassGround(const char* name, int size);    // mottled green-brown
Image makeGrassBlades(const char* name, int size);    // blade silhouettes in alpha (for AlphaMode::Mask)

}  // namespace tl
