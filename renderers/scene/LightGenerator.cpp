#include "LightGenerator.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "Random.h"

namespace tl {

namespace {

constexpr float TWO_PI = 6.28318530717958647692f;
constexpr uint32_t MIN_CLUSTERS = 8, MAX_CLUSTERS = 32;

// Saturated colour from hue h in [0,1) and saturation s, value 1 (piecewise linear, no trig).
glm::vec3 hueColor(float h, float s) {
    float h6 = h * 6.0f;
    int sector = std::min(5, int(h6));
    float f = h6 - float(sector);
    float p = 1.0f - s, q = 1.0f - s * f, t = 1.0f - s * (1.0f - f);
    switch (sector) {
        case 0: return {1, t, p};
        case 1: return {q, 1, p};
        case 2: return {p, 1, t};
        case 3: return {p, q, 1};
        case 4: return {t, p, 1};
        default: return {1, p, q};
    }
}

struct Region {
    glm::vec3 min, max;
};

Region shrunkBounds(const SceneData& scene) {
    Aabb b = scene.bounds;
    if (!b.valid()) b = Aabb{glm::vec3(-10, 0, -10), glm::vec3(10, 5, 10)};
    glm::vec3 margin = b.size() * 0.05f;
    return {b.min + margin, b.max - margin};
}

glm::vec3 uniformIn(Rng& rng, const Region& r) {
    float x = rng.range(r.min.x, r.max.x);
    float y = rng.range(r.min.y, r.max.y);
    float z = rng.range(r.min.z, r.max.z);
    return {x, y, z};
}

glm::vec3 floorPoint(Rng& rng, const Region& r, float floorY) {
    float x = rng.range(r.min.x, r.max.x);
    float y = floorY + rng.range(0.3f, 2.0f);
    float z = rng.range(r.min.z, r.max.z);
    return {x, y, z};
}

struct Clusters {
    std::vector<glm::vec3> centres;
    float spread = 1.0f;
};

Clusters makeClusters(const SceneData& scene, const Region& r, uint32_t seed) {
    Rng rng(hashCombine(seed, 0xC1057E55ull));
    Clusters c;
    uint32_t n = MIN_CLUSTERS + rng.below(MAX_CLUSTERS - MIN_CLUSTERS + 1);
    glm::vec3 size = r.max - r.min;
    float top = std::min(r.max.y, scene.floorY + std::max(1.0f, std::min(4.0f, size.y * 0.5f)));
    Region centres{r.min, r.max};
    centres.min.y = std::max(r.min.y, scene.floorY + 0.5f);
    centres.max.y = std::max(centres.min.y, top);
    for (uint32_t i = 0; i < n; ++i) c.centres.push_back(uniformIn(rng, centres));
    c.spread = std::max(0.05f, 0.03f * std::max(size.x, size.z));
    return c;
}

glm::vec3 clusterPoint(Rng& rng, const Clusters& c, const Region& r) {
    const glm::vec3& centre = c.centres[rng.below(uint32_t(c.centres.size()))];
    float dx = rng.gaussian();
    float dy = rng.gaussian();
    float dz = rng.gaussian();
    glm::vec3 p = centre + glm::vec3(dx, dy * 0.5f, dz) * c.spread;
    return glm::clamp(p, r.min, r.max);
}

}  // namespace

const char* toString(LightDistribution d) {
    switch (d) {
        case LightDistribution::Uniform: return "uniform";
        case LightDistribution::Floor: return "floor";
        case LightDistribution::Clusters: return "clusters";
    }
    return "uniform";
}

std::optional<LightDistribution> parseLightDistribution(std::string_view text) {
    std::string key(text);
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    for (LightDistribution d : {LightDistribution::Uniform, LightDistribution::Floor, LightDistribution::Clusters})
        if (key == toString(d)) return d;
    return std::nullopt;
}

std::vector<Light> generateLights(const SceneData& scene, const LightParams& params) {
    uint32_t count = std::min(params.count, MAX_LIGHTS);
    float rMin = std::max(0.0f, std::min(params.radiusMin, params.radiusMax));
    float rMax = std::max(params.radiusMin, params.radiusMax);
    Region region = shrunkBounds(scene);
    Clusters clusters;
    if (params.distribution == LightDistribution::Clusters) clusters = makeClusters(scene, region, params.seed);
    uint64_t stream = hashCombine(params.seed, uint64_t(params.distribution) + 1);

    std::vector<Light> lights(count);
    for (uint32_t i = 0; i < count; ++i) {
        Rng rng(hashCombine(stream, i));
        Light& l = lights[i];
        switch (params.distribution) {
            case LightDistribution::Uniform: l.animCenter = uniformIn(rng, region); break;
            case LightDistribution::Floor: l.animCenter = floorPoint(rng, region, scene.floorY); break;
            case LightDistribution::Clusters: l.animCenter = clusterPoint(rng, clusters, region); break;
        }
        l.position = l.animCenter;
        l.radius = rng.range(rMin, rMax);
        float hue = rng.unit();
        float saturation = rng.range(0.65f, 1.0f);
        l.color = hueColor(hue, saturation);
        l.intensity = rng.range(1.0f, 2.0f);
        l.animPhase = rng.range(0.0f, TWO_PI);
        l.animRadius = l.radius * rng.range(0.1f, 0.35f);
        l.animSpeed = rng.range(0.3f, 1.2f);
        if (rng.next() & 1) l.animSpeed = -l.animSpeed;
        l.animBob = l.animRadius * 0.3f;
        l.animBobSpeed = rng.range(0.5f, 1.5f);
    }
    return lights;
}

void animateLights(std::vector<Light>& lights, double timeSeconds) {
    for (Light& l : lights) {
        double a0 = l.animPhase, a = a0 + double(l.animSpeed) * timeSeconds;
        double r = l.animRadius;
        // A circle through animCenter: offset 0 at t = 0.
        double dx = r * (std::cos(a) - std::cos(a0));
        double dz = r * (std::sin(a) - std::sin(a0));
        double dy = double(l.animBob) * std::sin(double(l.animBobSpeed) * timeSeconds);
        l.position = l.animCenter + glm::vec3(float(dx), float(dy), float(dz));
    }
}

}  // namespace tl
