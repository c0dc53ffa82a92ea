#include "Camera.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

namespace tl {

glm::vec3 Camera::forward() const {
    float y = glm::radians(yawDeg), p = glm::radians(pitchDeg);
    return {std::sin(y) * std::cos(p), std::sin(p), -std::cos(y) * std::cos(p)};
}

glm::vec3 Camera::right() const { return glm::normalize(glm::cross(forward(), glm::vec3(0, 1, 0))); }

glm::mat4 Camera::view() const { return glm::lookAt(position, position + forward(), glm::vec3(0, 1, 0)); }

glm::mat4 Camera::proj(float aspect) const {
    return glm::perspective(glm::radians(fovYDeg), aspect, nearPlane, farPlane);
}

void Camera::setBookmark(const CameraBookmark& b) {
    position = b.position;
    yawDeg = b.yawDeg;
    pitchDeg = std::clamp(b.pitchDeg, -89.0f, 89.0f);
    fovYDeg = b.fovYDeg;
}

CameraBookmark Camera::bookmark(const std::string& name) const { return {name, position, yawDeg, pitchDeg, fovYDeg}; }

void Camera::orbit(const glm::vec3& target, float dYaw, float dPitch) {
    float dist = glm::length(position - target);
    yawDeg += dYaw;
    pitchDeg = std::clamp(pitchDeg + dPitch, -89.0f, 89.0f);
    position = target - forward() * dist;
}

}  // namespace tl
