// A scene = one loaded lrc asset plus gameplay-like motion of its handles. This is
// the part of the demo that uses lrc exactly as a game engine would: load the asset
// once, fill one HandleTransform per handle each frame, run a PoseJob into the
// vertex buffer the GPU will read.
#pragma once

#include <lrc/lrc.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <string>
#include <vector>

#include "../shaders/shared_layout.h"
#include "morph_scene.h"

// What drives one handle: a sway (rotation about the pivot), a twist about the limb
// axis, and optionally reaching for a moving target (the tip follows the target).
struct Motion {
  glm::vec3 sway_axis = glm::vec3(1, 0, 0);
  float sway_amplitude = 0.0f;  // radians
  float sway_frequency = 0.5f;  // Hz
  float phase = 0.0f;           // radians
  float twist_amplitude = 0.0f;
  float twist_frequency = 0.3f;
  float reach_radius = 0.0f;            // > 0: reach for a target circling around reach_centre
  glm::vec3 reach_centre = glm::vec3(0);  // offset from the rest tip
  glm::vec3 reach_axis = glm::vec3(0, 0, 1);
  float reach_frequency = 0.25f;
};

struct HandleState {
  std::string name;              // "roi/handle"
  lrc::HandleInfo info = {};
  glm::vec3 pivot = glm::vec3(0);
  glm::vec3 rest_centroid = glm::vec3(0);  // of the handle's rest vertices
  Motion motion;
  bool user_controlled = false;  // dragged in the window: reach for user_target
  glm::vec3 user_target = glm::vec3(0);
  glm::quat rotation = glm::quat(1, 0, 0, 0);  // this frame's A
  glm::vec3 translation = glm::vec3(0);
};

struct Scene {
  std::string name;
  lrc::Asset* asset = nullptr;
  std::vector<HandleState> handles;
  std::vector<lrc::HandleTransform> transforms;  // asset order, filled by animate_scene
  void* workspace = nullptr;                     // pose_workspace_size(), 64-byte aligned
  size_t workspace_size = 0;
  std::vector<gpu::SurfaceVertex> surface;       // per render vertex: accent = 1 on handle vertices
  float floor_y = 0.0f;                          // lowest rest vertex: the ground height
  glm::vec2 footprint = glm::vec2(0.5f);         // rest xz half extents (contact shadow)
  glm::vec3 base_color = glm::vec3(0.8f);
  glm::vec3 accent_color = glm::vec3(0.9f, 0.4f, 0.2f);
  glm::vec3 centre = glm::vec3(0);  // framing sphere of the rest mesh (slightly enlarged)
  float radius = 1.0f;
  lrc::Blend blend = lrc::Blend::rotation;
  double solve_ms = 0.0;  // last PoseJob::run()
  float camera_yaw = 0.55f, camera_pitch = 0.3f;  // initial view
  MorphClip morph;  // the "morph" scene: no asset, an in-between sequence played back
  bool is_morph() const { return !morph.frames.empty(); }
};

// The built-in sample characters (made by lrc-make-samples, baked by lrc-bake).
constexpr const char* kSampleScenes[] = {"creature", "cactus", "figure"};
// The shape-interpolation scene: `path` is the folder of lrc-morph in-betweens.
constexpr const char* kMorphScene = "morph";

// Loads `path`; `name` == kMorphScene loads the morph folder `path` instead of an
// asset; otherwise `name` picks the motion set (a sample name, anything else gets the
// default motion). Returns false with a message in `error`.
bool load_scene(Scene& scene, const std::string& path, const std::string& name, std::string& error);
void destroy_scene(Scene& scene);
// Computes every handle's transform for time `t` seconds (t = 0 is the rest pose).
void animate_scene(Scene& scene, float t);
// Runs the PoseJob into `out` (render-vertex order, DrawVertex layout), timing it.
lrc::Status pose_scene(Scene& scene, gpu::DrawVertex* out, size_t capacity);
// Where handle h's centroid is this frame (handles move rigidly by their transform).
glm::vec3 handle_position(const HandleState& h);
// What to draw, for asset and morph scenes alike.
const uint32_t* scene_indices(const Scene& scene);
uint32_t scene_index_count(const Scene& scene);
uint32_t scene_vertex_count(const Scene& scene);  // render vertices
uint32_t scene_handle_count(const Scene& scene);
// Index of the handle whose current position projects nearest to pixel (x, y), within max_pixels; -1 if none.
int pick_handle(const Scene& scene, const glm::mat4& view_projection, float width, float height, float x, float y,
                float max_pixels);
