#include "camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

void camera_frame(Camera& camera, glm::vec3 centre, float radius, float half_height) {
  camera.target = centre;
  float half = 0.5f * camera.fov_y;
  float half_x = std::atan(std::tan(half) * camera.aspect);
  float fit = std::min(half, half_x);
  camera.distance = radius / std::sin(fit);
  if (half_height > 0.0f)
    camera.distance = std::max(radius / std::sin(half_x), std::min(half_height, radius) / std::sin(half));
}

glm::vec3 camera_eye(const Camera& camera) {
  glm::vec3 dir(std::cos(camera.pitch) * std::sin(camera.yaw), std::sin(camera.pitch),
                std::cos(camera.pitch) * std::cos(camera.yaw));
  return camera.target + dir * camera.distance;
}

glm::mat4 camera_view(const Camera& camera) {
  return glm::lookAt(camera_eye(camera), camera.target, glm::vec3(0, 1, 0));
}

glm::mat4 camera_projection(const Camera& camera) {
  float near_plane = std::max(0.01f, camera.distance * 0.05f);
  float far_plane = camera.distance * 10.0f;
  glm::mat4 p =
      glm::perspective(camera.fov_y, camera.aspect, near_plane, far_plane);  // GLM_FORCE_DEPTH_ZERO_TO_ONE
  p[1][1] *= -1.0f;                                                          // Vulkan y points down
  return p;
}

void camera_orbit(Camera& camera, float dx, float dy) {
  camera.yaw -= dx * 0.008f;
  camera.pitch = std::clamp(camera.pitch + dy * 0.008f, -1.5f, 1.5f);
}

void camera_zoom(Camera& camera, float steps) {
  camera.distance = std::clamp(camera.distance * std::pow(0.9f, steps), 0.2f, 100.0f);
}

glm::vec3 camera_project(const glm::mat4& vp, glm::vec3 world, float width, float height) {
  glm::vec4 clip = vp * glm::vec4(world, 1.0f);
  glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return glm::vec3((ndc.x * 0.5f + 0.5f) * width, (ndc.y * 0.5f + 0.5f) * height, ndc.z);
}

glm::vec3 camera_unproject(const glm::mat4& vp, float px, float py, float ndc_depth, float width,
                           float height) {
  glm::vec4 ndc(px / width * 2.0f - 1.0f, py / height * 2.0f - 1.0f, ndc_depth, 1.0f);
  glm::vec4 world = glm::inverse(vp) * ndc;
  return glm::vec3(world) / world.w;
}
