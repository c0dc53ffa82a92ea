// Camera: position + yaw/pitch (degrees), perspective projection. GL-free.
// forward = (sin(yaw)cos(pitch), sin(pitch), -cos(yaw)cos(pitch)): yaw 0 looks down -Z,
// yaw 90 down +X; Y is up. Fly (WASD + mouse) and orbit (around a target) both edit it.
#pragma once
#include <glm/glm.hpp>

#include "SceneData.h"

namespace tl {

struct Camera {
    glm::vec3 position{0, 1.7f, 0};
    float yawDeg = 0;
    float pitchDeg = 0;
    float fovYDeg = 60;
    float nearPlane = 0.1f;
    float farPlane = 500.0f;

    glm::vec3 forward() const;
    glm::vec3 right() const;
    glm::mat4 view() const;
    glm::mat4 proj(float aspect) const;

    void setBookmark(const CameraBookmark& b);
    CameraBookmark bookmark(const std::string& name) const;
    // Orbit: rotate around a target at the current distance.
    void orbit(const glm::vec3& target, float dYawDeg, float dPitchDeg);
};

}  // namespace tl
