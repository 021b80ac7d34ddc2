// Orbit camera framing a bounding sphere; Vulkan clip space (y down, depth 0..1).
#pragma once

#include <glm/glm.hpp>

struct Camera {
  glm::vec3 target = glm::vec3(0.0f);
  float distance = 3.0f;
  float yaw = 0.5f;     // radians about +y
  float pitch = 0.25f;  // radians above the horizon
  float fov_y = 0.7f;   // radians
  float aspect = 1.0f;
};

// Places the camera so a sphere (centre, radius) fills the view for this aspect.
// half_height > 0: what is framed is a row only that tall (up and down from the
// centre) and the sphere's width across, so a wide view can come closer.
void camera_frame(Camera& camera, glm::vec3 centre, float radius, float half_height = 0.0f);
glm::vec3 camera_eye(const Camera& camera);
glm::mat4 camera_view(const Camera& camera);
glm::mat4 camera_projection(const Camera& camera);  // near/far from distance
// Arcball-style orbit from a mouse drag in pixels.
void camera_orbit(Camera& camera, float dx_pixels, float dy_pixels);
void camera_zoom(Camera& camera, float wheel_steps);
// World -> pixel (x right, y down) and back at a given NDC depth.
glm::vec3 camera_project(const glm::mat4& view_projection, glm::vec3 world, float width, float height);
glm::vec3 camera_unproject(const glm::mat4& view_projection, float px, float py, float ndc_depth, float width,
                           float height);
