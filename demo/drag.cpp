#include "drag.h"

#include "camera.h"

#include <cmath>

Ray pixel_ray(const glm::mat4& view_projection, float px, float py, float width, float height) {
  const glm::vec3 near_point = camera_unproject(view_projection, px, py, 0.0f, width, height);
  const glm::vec3 far_point = camera_unproject(view_projection, px, py, 1.0f, width, height);
  return {near_point, glm::normalize(far_point - near_point)};
}

int pick_handle(const Scene& scene, const glm::mat4& view_projection, float width, float height, float px,
                float py, float max_pixels, int* vertex) {
  int best = -1, best_vertex = -1;
  float best_d = max_pixels;
  auto consider = [&](glm::vec3 world, int handle, int k) {
    const glm::vec4 clip = view_projection * glm::vec4(world, 1.0f);
    if (clip.w <= 0.0f) return;  // behind the camera
    const glm::vec3 p = camera_project(view_projection, world, width, height);
    const float d = std::hypot(p.x - px, p.y - py);
    if (d < best_d) {
      best_d = d;
      best = handle;
      best_vertex = k;
    }
  };
  for (size_t i = 0; i < scene.handles.size(); ++i) {
    const HandleState& h = scene.handles[i];
    consider(handle_pivot(h), int(i), -1);
    for (size_t k = 0; k < h.posed_vertices.size(); ++k) consider(h.posed_vertices[k], int(i), int(k));
  }
  if (vertex) *vertex = best_vertex;
  return best;
}

glm::vec3 grabbed_point(const Scene& scene, const Drag& drag) {
  const HandleState& h = scene.handles[size_t(drag.handle)];
  return drag.vertex >= 0 ? h.posed_vertices[size_t(drag.vertex)] : handle_pivot(h);
}

namespace {

// Where the ray meets the plane; false when it runs parallel to it (or away from it).
bool intersect(const Ray& ray, glm::vec3 point, glm::vec3 normal, glm::vec3& hit) {
  const float denom = glm::dot(ray.direction, normal);
  if (std::fabs(denom) < 1e-6f) return false;
  const float s = glm::dot(point - ray.origin, normal) / denom;
  if (!(s > 0.0f)) return false;
  hit = ray.origin + s * ray.direction;
  return true;
}

}  // namespace

bool start_drag(Scene& scene, Drag& drag, const glm::mat4& view_projection, glm::vec3 view_direction,
                float width, float height, float px, float py, float max_pixels) {
  drag = Drag{};
  scene.read_back_handles();  // where the last pose put every handle
  int vertex = -1;
  const int picked = pick_handle(scene, view_projection, width, height, px, py, max_pixels, &vertex);
  if (picked < 0) return false;
  HandleState& h = scene.handles[size_t(picked)];
  drag.handle = picked;
  drag.vertex = vertex;
  drag.plane_point = drag.goal = grabbed_point(scene, drag);
  drag.plane_normal = glm::normalize(view_direction);
  if (!intersect(pixel_ray(view_projection, px, py, width, height), drag.plane_point, drag.plane_normal,
                 drag.grab))
    drag.grab = drag.plane_point;
  drag.start_translation = h.translation;  // the pivot stays where it is now
  h.dragged = true;
  h.drag_translation = drag.start_translation;
  return true;
}

void move_drag(Scene& scene, Drag& drag, const glm::mat4& view_projection, float width, float height,
               float px, float py) {
  if (drag.handle < 0 || size_t(drag.handle) >= scene.handles.size()) return;
  glm::vec3 hit;
  if (intersect(pixel_ray(view_projection, px, py, width, height), drag.plane_point, drag.plane_normal, hit))
    drag.goal = drag.plane_point + (hit - drag.grab);
  HandleState& h = scene.handles[size_t(drag.handle)];
  if (drag.vertex < 0) {  // the pivot: exactly under the cursor
    h.drag_translation = drag.start_translation + (drag.goal - drag.plane_point);
    return;
  }
  // A vertex: close the loop through the last pose (the rotation is the runtime's).
  glm::vec3 change = h.drag_translation + (drag.goal - grabbed_point(scene, drag)) - drag.start_translation;
  const float limit = 4.0f * scene.radius, length = glm::length(change);
  if (length > limit) change *= limit / length;
  h.drag_translation = drag.start_translation + change;
}
