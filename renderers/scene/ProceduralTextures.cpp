#include "ProceduralTextures.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "Random.h"

namespace tl {

namespace {

uint8_t toByte(float v) { return uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

Image blankImage(const char* name, int size, bool srgb) {
    Image img;
    img.name = name;
    img.width = img.height = size;
    img.srgb = srgb;
    img.rgba8.assign(size_t(size) * size * 4, 255);
    return img;
}

void setPixel(Image& img, int x, int y, const glm::vec3& c, float a = 1.0f) {
    uint8_t* p = &img.rgba8[(size_t(y) * img.width + x) * 4];
    p[0] = toByte(c.x);
    p[1] = toByte(c.y);
    p[2] = toByte(c.z);
    p[3] = toByte(a);
}

float hashUnit(uint64_t a, uint64_t b) { return float(uint32_t(hashCombine(a, b) >> 40)) * (1.0f / 16777216.0f); }

// Block id and distance (pixels) to the nearest mortar line at pixel (x, y).
struct BlockSample {
    uint32_t id;
    float edgeDistance;
};

BlockSample sampleBlocks(const BlockPattern& p, int x, int y) {
    int bw = p.size / p.columns, bh = p.size / p.rows;
    int row = y / bh;
    int shift = (p.staggered && (row & 1)) ? bw / 2 : 0;
    int xs = (x + shift) % p.size;
    int col = xs / bw;
    int lx = xs - col * bw, ly = y - row * bh;
    float d = float(std::min(std::min(lx, bw - 1 - lx), std::min(ly, bh - 1 - ly)));
    return {uint32_t(row * p.columns + col), d};
}

// Height in [0,1]: 0 in the mortar, a bevelled block with a little surface noise.
float blockHeight(const BlockPattern& p, int x, int y) {
    BlockSample s = sampleBlocks(p, x, y);
    float m = float(p.mortarPx) * 0.5f;
    if (s.edgeDistance < m) return 0.0f;
    float bevel = std::min(1.0f, (s.edgeDistance - m) / 3.0f);
    float grain = tileNoise(float(x) / 16.0f, float(y) / 16.0f, p.size / 16, p.seed + 7);
    return 0.6f * bevel + 0.4f * bevel * grain;
}

}  // namespace

float tileNoise(float x, float y, int period, uint64_t seed) {
    period = std::max(period, 1);
    float fx = std::floor(x), fy = std::floor(y);
    int ix = int(fx), iy = int(fy);
    float tx = x - fx, ty = y - fy;
    tx = tx * tx * (3.0f - 2.0f * tx);
    ty = ty * ty * (3.0f - 2.0f * ty);
    auto lattice = [&](int i, int j) {
        uint64_t wi = uint64_t(((i % period) + period) % period), wj = uint64_t(((j % period) + period) % period);
        return hashUnit(seed, wi * 0x10001ull + wj);
    };
    float a = lattice(ix, iy), b = lattice(ix + 1, iy), c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
    float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
    return top + (bottom - top) * ty;
}

Image makeBlockColor(const char* name, const BlockPattern& p, const glm::vec3& stone, const glm::vec3& mortar) {
    Image img = blankImage(name, p.size, true);
    for (int y = 0; y < p.size; ++y)
        for (int x = 0; x < p.size; ++x) {
            BlockSample s = sampleBlocks(p, x, y);
            float tone = 0.85f + 0.3f * hashUnit(p.seed, s.id);
            float n = tileNoise(float(x) / 8.0f, float(y) / 8.0f, p.size / 8, p.seed + 3);
            float fine = hashUnit(p.seed + 11, uint64_t(y) * 4096 + uint64_t(x));
            glm::vec3 c = stone * (tone * (0.85f + 0.2f * n + 0.06f * fine));
            if (s.edgeDistance < float(p.mortarPx) * 0.5f) c = mortar * (0.9f + 0.1f * fine);
            setPixel(img, x, y, c);
        }
    return img;
}

Image makeBlockNormal(const char* name, const BlockPattern& p, float strength) {
    Image img = blankImage(name, p.size, false);
    std::vector<float> h(size_t(p.size) * p.size);
    for (int y = 0; y < p.size; ++y)
        for (int x = 0; x < p.size; ++x) h[size_t(y) * p.size + x] = blockHeight(p, x, y);
    auto at = [&](int x, int y) { return h[size_t((y + p.size) % p.size) * p.size + size_t((x + p.size) % p.size)]; };
    for (int y = 0; y < p.size; ++y)
        for (int x = 0; x < p.size; ++x) {
            float dx = (at(x + 1, y) - at(x - 1, y)) * strength;
            float dy = (at(x, y + 1) - at(x, y - 1)) * strength;
            // Tangent space as decoded with glTF tangents (T = +u, B = cross(N, T) * w = +v, i.e.
            // down the rows; generateTangents and the glTF sample models agree): n = (-dh/du, -dh/dv, 1).
            glm::vec3 n = glm::normalize(glm::vec3(-dx, -dy, 1.0f));
            setPixel(img, x, y, n * 0.5f + 0.5f);
        }
    return img;
}

Image makeClothColor(const char* name, int size) {
    Image img = blankImage(name, size, true);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            bool warp = ((x / 2) + (y / 6)) & 1;
            float weave = warp ? 0.92f : 1.0f;
            float u = float(x) / float(size);
            bool stripe = (u > 0.06f && u < 0.1f) || (u > 0.9f && u < 0.94f);
            float n = tileNoise(float(x) / 32.0f, float(y) / 32.0f, size / 32, 5);
            glm::vec3 c(weave * (0.9f + 0.1f * n));
            if (stripe) c = glm::vec3(1.0f, 0.85f, 0.4f);  // gold border stripes
            setPixel(img, x, y, c);
        }
    return img;
}

Image makeGrassGround(const char* name, int size) {
    Image img = blankImage(name, size, true);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            float n1 = tileNoise(float(x) / 32.0f, float(y) / 32.0f, size / 32, 21);
            float n2 = tileNoise(float(x) / 4.0f, float(y) / 4.0f, size / 4, 22);
            glm::vec3 grass(0.30f, 0.45f, 0.16f), soil(0.42f, 0.34f, 0.22f);
            float t = std::clamp((n1 - 0.35f) * 2.5f, 0.0f, 1.0f);
            setPixel(img, x, y, (grass * (1.0f - t) + soil * t) * (0.8f + 0.35f * n2));
        }
    return img;
}

Image makeGrassBlades(const char* name, int size) {
    Image img = blankImage(name, size, true);
    std::fill(img.rgba8.begin(), img.rgba8.end(), uint8_t(0));
    Rng rng(99);
    for (int b = 0; b < 24; ++b) {
        float cx = rng.range(0.05f, 0.95f) * float(size);
        float width = rng.range(0.015f, 0.03f) * float(size);
        float top = rng.range(0.0f, 0.35f) * float(size);
        float lean = rng.range(-0.15f, 0.15f) * float(size);
        float shade = rng.range(0.75f, 1.0f);
        for (int y = int(top); y < size; ++y) {
            float t = (float(y) - top) / (float(size) - top);  // 0 at the tip, 1 at the root
            float x0 = cx + lean * (1.0f - t) * (1.0f - t);
            float half = width * std::min(1.0f, t * 3.0f);
            for (int x = std::max(0, int(x0 - half)); x <= std::min(size - 1, int(x0 + half)); ++x)
                setPixel(img, x, y, glm::vec3(0.35f, 0.6f, 0.2f) * (shade * (0.6f + 0.4f * (1.0f - t))), 1.0f);
        }
    }
    return img;
}

}  // namespace tl
