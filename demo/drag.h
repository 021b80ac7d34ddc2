// Dragging a handle with the mouse, as a position-only handle
// (lrc::HandleTransform::position_only): the windowed loop feeds it the cursor,
// the headless scripted drag (--drag HANDLE --to X,Y) feeds it scripted pixels;
// both go through these functions: pixel -> camera ray -> the plane through the
// handle's pivot facing the camera -> the handle's translation.
#pragma once

#include <glm/glm.hpp>

#include "scenes.h"

struct Ray {
  glm::vec3 origin = glm::vec3(0), direction = glm::vec3(0, 0, -1);  // direction unit length
};

// The camera ray through pixel (px, py) (x right, y down) of a width x height view.
Ray pixel_ray(const glm::mat4& view_projection, float px, float py, float width, float height);

// The handle with a candidate point (its current pivot, or one of its vertices as
// the last pose() left them) projecting nearest to pixel (px, py), within
// max_pixels; -1 if none.
int pick_handle(const Scene& scene, const glm::mat4& view_projection, float width, float height, float px, float py,
                float max_pixels);

struct Drag {
  int handle = -1;                      // -1: no drag
  glm::vec3 plane_point = glm::vec3(0);  // the pivot when pressed
  glm::vec3 plane_normal = glm::vec3(0, 0, 1);
  glm::vec3 grab = glm::vec3(0);         // where the press ray met the plane
  glm::vec3 start_translation = glm::vec3(0);
};

// Mouse press at (px, py): picks a handle (pick_handle) and starts dragging it in
// the plane through its current pivot, normal `view_direction` (camera forward).
// The handle becomes position-only at its current pivot, so nothing jumps. False
// (drag.handle = -1) when no handle is within max_pixels.
bool start_drag(Scene& scene, Drag& drag, const glm::mat4& view_projection, glm::vec3 view_direction, float width,
                float height, float px, float py, float max_pixels);
// The cursor is at (px, py): the pivot moves by what the cursor ray moved in the
// drag plane (a press on the pivot itself puts the pivot under the cursor). A ray
// parallel to the plane leaves the handle where it is.
void move_drag(Scene& scene, const Drag& drag, const glm::mat4& view_projection, float width, float height, float px,
               float py);
// Mouse release: the handle stays where it was left (still position-only) until R.
inline void end_drag(Drag& drag) { drag.handle = -1; }
