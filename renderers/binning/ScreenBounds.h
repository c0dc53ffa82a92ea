// ScreenBounds.h: C++ side of shaders/shared/light_bounds.h. Picks the bound method for one
// light (world xyz, radius) and holds the per-frame view data the methods need.
// The maths lives in light_bounds.h so the GPU tiler runs the very same code.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace tl::binning {

enum class BoundsMethod {
    Sphere,        // exact near-clipped sphere projection (tl_boundsSphere)
    AabbCorners,   // thesis's 8 AABB corners, full screen when a corner is behind the eye
    NaiveCorners,  // thesis as written: loses lights crossing the near plane
};
std::string_view toString(BoundsMethod m);  // "sphere", "aabb-corners", "naive-corners"
std::optional<BoundsMethod> parseBoundsMethod(std::string_view s);
std::span<const std::string_view> boundsMethodNames();

// Everything a frame's bounds need, computed once per bin() call.
struct ViewSetup {
    glm::mat4 view{1.0f};
    glm::mat4 proj{1.0f};
    glm::mat4 viewProj{1.0f};
    glm::vec2 viewport{1.0f};
    float nearZ = 0.1f;   // positive distances, read back from proj
    float farZ = 100.0f;

    static ViewSetup make(const glm::mat4& view, const glm::mat4& proj, glm::vec2 viewport);
};

// Sphere vs view frustum (6 planes) of a world-space light; the cull every method shares.
bool sphereInFrustum(const glm::vec4& lightWorld, const ViewSetup& v);

// Pixel rect vec4(minX, minY, maxX, maxY) clipped to the viewport, empty (!(min <= max)) when
// the method finds nothing on screen. Does not frustum-cull the corner methods.
glm::vec4 screenBounds(BoundsMethod m, const glm::vec4& lightWorld, const ViewSetup& v);

}  // namespace tl::binning
