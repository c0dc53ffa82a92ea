#include "ScreenBounds.h"

#include <array>

#include "light_bounds.h"

namespace tl::binning {

namespace {
constexpr std::array<std::string_view, 3> BOUNDS_NAMES = {"sphere", "aabb-corners", "naive-corners"};
}

std::string_view toString(BoundsMethod m) { return BOUNDS_NAMES[size_t(m)]; }

std::optional<BoundsMethod> parseBoundsMethod(std::string_view s)
{
    for (size_t i = 0; i < BOUNDS_NAMES.size(); ++i)
        if (BOUNDS_NAMES[i] == s) return BoundsMethod(i);
    return std::nullopt;
}

std::span<const std::string_view> boundsMethodNames() { return BOUNDS_NAMES; }

ViewSetup ViewSetup::make(const glm::mat4& view, const glm::mat4& proj, glm::vec2 viewport)
{
    ViewSetup v;
    v.view = view;
    v.proj = proj;
    v.viewProj = proj * view;
    v.viewport = viewport;
    const glm::vec2 nf = gpu::tl_projNearFar(proj);
    v.nearZ = nf.x;
    v.farZ = nf.y;
    return v;
}

bool sphereInFrustum(const glm::vec4& lightWorld, const ViewSetup& v)
{
    const glm::vec3 c = glm::vec3(v.view * glm::vec4(glm::vec3(lightWorld), 1.0f));
    return gpu::tl_sphereInFrustum(c, lightWorld.w, v.proj);
}

glm::vec4 screenBounds(BoundsMethod m, const glm::vec4& lightWorld, const ViewSetup& v)
{
    const glm::vec3 world(lightWorld);
    const float r = lightWorld.w;
    switch (m) {
    case BoundsMethod::Sphere:
        return gpu::tl_boundsSphere(glm::vec3(v.view * glm::vec4(world, 1.0f)), r, v.proj, v.viewport);
    case BoundsMethod::AabbCorners:
        return gpu::tl_boundsAabbCorners(world, r, v.viewProj, v.viewport);
    case BoundsMethod::NaiveCorners:
        return gpu::tl_boundsNaiveCorners(world, r, v.viewProj, v.viewport);
    }
    return gpu::tl_emptyRect();
}

}  // namespace tl::binning
