// LightGenerator: deterministic point-light sets for a scene, and their animation.
//
//   uniform   anywhere in the scene bounds (shrunk by 5% on each side)
//   floor     0.3-2 m above SceneData::floorY, anywhere in the bounds' xz
//   clusters  8-32 hot spots (count fixed by the seed) with a gaussian-ish spread, so lights
//             crowd a few screen tiles
//
// Same seed and parameters -> bit-identical lights on every platform (own PRNG, own float
// conversion, no std distributions, no libm in generation). Light i depends only on the seed,
// the distribution and i, so a larger count extends a smaller set. animateLights moves each
// light on a small circle through its generated position plus a vertical bob; at t = 0 every
// light is exactly at animCenter.
#pragma once
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "SceneData.h"

namespace tl {

struct Light {
    glm::vec3 position{0};
    float radius = 1.0f;
    glm::vec3 color{1};
    float intensity = 1.0f;
    glm::vec3 animCenter{0};  // generated position (where the light is at t = 0)
    float animPhase = 0.0f;   // radians
    float animRadius = 0.0f;  // orbit radius, world units
    float animSpeed = 0.0f;   // radians per second (sign = direction)
    float animBob = 0.0f;     // vertical bob amplitude, world units
    float animBobSpeed = 0.0f;
};
static_assert(sizeof(Light) == 64, "Light is 16 floats");

enum class LightDistribution { Uniform, Floor, Clusters };

constexpr uint32_t MAX_LIGHTS = 1000000;

const char* toString(LightDistribution d);
// "uniform", "floor", "clusters" (case-insensitive); nullopt otherwise.
std::optional<LightDistribution> parseLightDistribution(std::string_view text);

struct LightParams {
    uint32_t count = 1024;  // clamped to MAX_LIGHTS
    float radiusMin = 1.0f;
    float radiusMax = 3.0f;
    LightDistribution distribution = LightDistribution::Uniform;
    uint32_t seed = 1;
};

std::vector<Light> generateLights(const SceneData& scene, const LightParams& params);
// Sets every light's position from its animation parameters at time t (deterministic in t).
void animateLights(std::vector<Light>& lights, double timeSeconds);

}  // namespace tl
