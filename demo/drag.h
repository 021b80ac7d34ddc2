// Dragging a handle with the mouse, as a position-only handle
// (lrc::HandleTransform::position_only): the windowed loop feeds it the cursor,
// the headless scripted drag (--drag HANDLE --to X,Y) feeds it scripted pixels;
// both go through these functions: pixel -> camera ray -> the plane through the
// grabbed point facing the camera -> the handle's translation.
//
// The grabbed point is the pick's candidate: the handle's pivot or one of its
// vertices. A grabbed pivot moves exactly with the cursor (the position-only
// handle's pivot goes to pivot + translation). A grabbed vertex is kept under the
// cursor in closed loop: the runtime infers the handle's rotation, so each frame
// the translation is corrected by what the vertex, as the last PoseJob put it,
// still misses (translation += goal - vertex); that settles within a few frames.
#pragma once

#include <glm/glm.hpp>

#include "scenes.h"

struct Ray {
  glm::vec3 origin = glm::vec3(0), direction = glm::vec3(0, 0, -1);  // direction unit length
};

// The camera ray through pixel (px, py) (x right, y down) of a width x height view.
Ray pixel_ray(const glm::mat4& view_projection, float px, float py, float width, float height);

// The handle with a candidate point (its current pivot, or one of its vertices as
// the last pose() left them; start_drag reads them back first) projecting nearest
// to pixel (px, py), within max_pixels; -1 if none. *vertex (when not null): that vertex's index in the
// handle's vertex list, or -1 when the pivot was nearest.
int pick_handle(const Scene& scene, const glm::mat4& view_projection, float width, float height, float px,
                float py, float max_pixels, int* vertex = nullptr);

struct Drag {
  int handle = -1;                       // -1: no drag
  int vertex = -1;                       // the grabbed handle vertex; -1: the pivot
  glm::vec3 plane_point = glm::vec3(0);  // the grabbed point when pressed
  glm::vec3 plane_normal = glm::vec3(0, 0, 1);
  glm::vec3 grab = glm::vec3(0);  // where the press ray met the plane
  glm::vec3 start_translation = glm::vec3(0);
  glm::vec3 goal = glm::vec3(0);  // where the grabbed point should be
};

// Mouse press at (px, py): picks a handle (pick_handle) and starts dragging it in
// the plane through the grabbed point, normal `view_direction` (camera forward).
// The handle becomes position-only at its current pivot, so nothing jumps. False
// (drag.handle = -1) when no handle is within max_pixels.
bool start_drag(Scene& scene, Drag& drag, const glm::mat4& view_projection, glm::vec3 view_direction,
                float width, float height, float px, float py, float max_pixels);
// Call every frame of the drag, before Scene::animate: the cursor is at (px, py);
// the grabbed point's goal moves by what the cursor ray moved in the drag plane (a
// press on the point itself keeps it under the cursor). A grabbed pivot goes there
// at once; a grabbed vertex is corrected towards it from the last pose (the
// translation's change since the press is kept within 4 framing radii). A ray
// parallel to the plane leaves the goal where it was.
void move_drag(Scene& scene, Drag& drag, const glm::mat4& view_projection, float width, float height,
               float px, float py);
// Where the grabbed point is now: the pivot target, or the vertex as last posed.
glm::vec3 grabbed_point(const Scene& scene, const Drag& drag);
// Mouse release: the handle stays where it was left (still position-only) until R.
inline void end_drag(Drag& drag) { drag.handle = -1; }
