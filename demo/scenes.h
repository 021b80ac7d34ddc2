// A scene is what the demo draws: either one loaded lrc asset plus gameplay-like
// motion of its handles (AssetScene: the part of the demo that uses lrc exactly as
// a game engine would: load the asset once, fill one HandleTransform per handle
// each frame, run a PoseJob into the vertex buffer the GPU will read), or the
// lrc-morph in-betweens played back (MorphScene).
#pragma once

#include <lrc/lrc.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../shaders/shared_layout.h"
#include "material.h"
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
  float reach_radius = 0.0f;              // > 0: reach for a target circling around reach_centre
  glm::vec3 reach_centre = glm::vec3(0);  // offset from the rest tip
  glm::vec3 reach_axis = glm::vec3(0, 0, 1);
  float reach_frequency = 0.25f;
};

struct HandleState {
  std::string name;  // "roi/handle"
  lrc::HandleInfo info = {};
  glm::vec3 pivot = glm::vec3(0);
  glm::vec3 rest_centroid = glm::vec3(0);  // of the handle's rest vertices
  Motion motion;
  // Dragged with the mouse (demo/drag.h): a position-only handle
  // (HandleTransform::position_only), its pivot at pivot + drag_translation; the
  // runtime infers its rotation. Stays so after the release, until R.
  bool dragged = false;
  glm::vec3 drag_translation = glm::vec3(0);
  glm::quat rotation = glm::quat(1, 0, 0, 0);  // this frame's A (not known to the demo while dragged)
  glm::vec3 translation = glm::vec3(0);        // this frame's t: the pivot is at pivot + translation
  // The handle's vertices: rest positions, one render vertex each, and where the
  // last pose() put them (read back from the PoseJob output: every frame while
  // dragged, for the closed loop; for all handles by read_back_handles(), at a press).
  std::vector<glm::vec3> rest_vertices;
  std::vector<uint32_t> render_vertices;
  std::vector<glm::vec3> posed_vertices;
};

// What the renderer needs from a scene, asset-driven or played back: framing,
// colours, the index buffer and, each frame, the vertices. The kind is chosen once,
// at load (load_scene picks AssetScene or MorphScene); the main loop only calls
// this interface and never asks which kind it has.
class Scene {
 public:
  virtual ~Scene() = default;
  std::string name;
  std::vector<HandleState> handles;         // draggable handles (none for the morph playback)
  std::vector<gpu::SurfaceVertex> surface;  // per render vertex: accent = 1 on handle vertices
  // Points the frame checker looks at beside the handles (handles.txt): with
  // --skinning all, each handle of the DQS and LBS copies ("dqs@roi/handle") and the
  // middle of each label ("label@DQS"), rest positions.
  std::vector<std::pair<std::string, glm::vec3>> marks;
  float floor_y = 0.0f;                   // lowest rest vertex: the ground height
  glm::vec2 footprint = glm::vec2(0.5f);  // rest xz half extents (contact shadow)
  glm::vec3 base_color = glm::vec3(0.8f);
  glm::vec3 accent_color = glm::vec3(0.9f, 0.4f, 0.2f);
  BaseColor material;               // from --source CHAR.glb: base colour texture (width 0: none) and factor
  glm::vec3 centre = glm::vec3(0);  // framing sphere of the rest mesh (slightly enlarged)
  float radius = 1.0f;
  float frame_half_height = 0.0f;  // > 0: a row of copies this tall about the centre (camera_frame)
  float camera_yaw = 0.55f, camera_pitch = 0.3f;  // initial view
  double frame_ms = 0.0;                          // the last pose(): the PoseJob, or the playback's blend

  // Advances the motion to time `t` seconds (t = 0 is the rest pose).
  virtual void animate(float t) = 0;
  // Writes this frame's vertices (render-vertex order, DrawVertex layout) into `out`,
  // timing it in frame_ms. False with `error` naming the problem (outputs then
  // undefined for this frame).
  virtual bool pose(gpu::DrawVertex* out, size_t capacity, std::string& error) = 0;
  virtual const uint32_t* indices() const = 0;
  virtual uint32_t index_count() const = 0;
  virtual uint32_t vertex_count() const = 0;  // render vertices
  // Blend of an lrc asset (no effect on a playback, which shows its own).
  virtual void set_blend(lrc::Blend) {}
  virtual void toggle_blend() {}
  // PoseJob::iterations (as-rigid-as-possible refinement; 0 = the one-shot solve)
  // and the toggle between that count and 0 (no effect on a playback).
  virtual void set_iterations(uint32_t) {}
  virtual void toggle_refinement() {}
  // Refreshes every handle's posed_vertices from the last pose()'s output (the
  // vertex buffer may be uncached: done once per press, not per frame).
  virtual void read_back_handles() {}
  // For the title bar: "solve" or "playback", and what is shown ("blend rotation", "t 0.42: ...").
  virtual const char* timing_label() const = 0;
  virtual std::string state_label() const = 0;
};

// What a skinned asset (one with a skeleton and skin weights, lrc-bake --rig skin)
// shows: lrc beside linear blend skinning of the same pose (both); lrc, dual
// quaternion skinning and linear blend skinning side by side, each labelled (all);
// or one of them alone, where the asset is.
enum class SkinView { both, lrc, lbs, dqs, all };

// Load-time choices the command line makes.
struct SceneOptions {
  std::string clip;  // skinned assets: the clip to play (empty: the first one)
  SkinView skin_view = SkinView::both;
  std::string source;  // the glTF the asset was baked from: its base colour (material.h)
};

// One loaded lrc asset plus gameplay-like motion of its handles. A skinned asset
// plays its baked clips instead, as an engine's animation system drives it: per
// frame the runtime's sampler (sample_animation) gives the joint locals, then
// handle_transforms_from_joints (forward kinematics + handle transforms with
// rotation vectors), the PoseJob, and skin_linear_blend / skin_dual_quaternion of
// the same joint world matrices for the skinned copies drawn beside it (docs/demo.md).
class AssetScene final : public Scene {
 public:
  // `motion` picks the motion set and colours (a sample name; anything else gets the default).
  static std::unique_ptr<AssetScene> load(const std::string& path, const std::string& motion,
                                          const SceneOptions& options, std::string& error);
  ~AssetScene() override;
  void animate(float t) override;
  bool pose(gpu::DrawVertex* out, size_t capacity, std::string& error) override;
  const uint32_t* indices() const override;
  uint32_t index_count() const override;
  uint32_t vertex_count() const override;
  void set_blend(lrc::Blend blend) override { blend_ = blend; }
  void toggle_blend() override;
  void set_iterations(uint32_t iterations) override;
  void toggle_refinement() override { refine_ = !refine_; }
  uint32_t iterations() const { return refine_ ? iterations_ : 0; }
  void read_back_handles() override;
  const char* timing_label() const override { return "solve"; }
  std::string state_label() const override;

 private:
  AssetScene() = default;
  static void read_back(HandleState& h, const gpu::DrawVertex* out);
  void frame_rest_mesh();
  void read_handles();
  void pick_colours(const std::string& motion);
  bool setup_skinning(const SceneOptions& options, std::string& error);
  bool pick_clip(const std::string& clip, std::string& error);
  void find_bone_axes();
  void paint_arm_stripes();
  void lay_out_copies();
  void add_labels(const glm::vec3& right, float lo_r, float hi_r, float lo_y, float hi_y);
  bool skin_copy(bool dqs, const glm::vec3& offset, gpu::DrawVertex* dest, double& ms, std::string& error);
  bool run_pose_job(gpu::DrawVertex* out, size_t capacity, std::string& error);
  bool apply_material(const std::string& source, std::string& error);
  void animate_skeleton(float t);
  lrc::Asset* asset_ = nullptr;
  std::vector<lrc::HandleTransform> transforms_;  // asset order, filled by animate()
  void* workspace_ = nullptr;                     // pose_workspace_size() bytes, 64-byte aligned
  size_t workspace_size_ = 0;
  lrc::Blend blend_ = lrc::Blend::rotation;
  uint32_t iterations_ = lrc::kRecommendedIterations;  // when refinement is on: the cap
  uint32_t iterations_used_ = 0;  // the last frame's, most over the ROIs (PoseJob::iterations_used)
  const gpu::DrawVertex* last_output_ = nullptr;  // the last successful pose()'s vertices
  bool refine_ = true;

  // Skinned playback (asset_joint_count() > 0 and skin weights).
  bool skinned_ = false;
  SkinView view_ = SkinView::both;
  int32_t clip_ = -1;  // -1: the asset has no clip, the joints bend procedurally
  std::string clip_name_;
  float clip_duration_ = 0.0f, clip_time_ = 0.0f;
  std::vector<lrc::JointLocal> rest_locals_, locals_;
  std::vector<glm::vec3> bone_axis_;  // procedural motion: each moved joint's twist axis (local), else 0
  std::vector<float> joint_worlds_, rotation_vectors_;
  // handle_transforms_from_joints' unwrap state, carried frame to frame (zeros: rest;
  // reset when the clip starts over), so joints turn as the motion turns them.
  std::vector<float> unwrap_;
  // Per joint its twist about its bone, applied after the solve (an asset with twist
  // fields; empty otherwise): handle_transforms_and_twists_from_joints -> PoseJob::twists.
  std::vector<lrc::JointTwist> twists_;
  void* skin_workspace_ = nullptr;  // skin_workspace_size() bytes, 64-byte aligned
  size_t skin_workspace_size_ = 0;
  lrc::Status animate_status_ = lrc::Status::ok;  // the last animate()'s runtime calls
  // The copies drawn side by side: 1; 2 (both: lrc, then LBS shifted by copy_offset_);
  // 3 (all: lrc, DQS shifted by copy_offset_, LBS by twice it), each with its label.
  uint32_t copies_ = 1;
  std::vector<uint32_t> copy_indices_;  // render indices of every copy, then the labels'
  glm::vec3 copy_offset_ = glm::vec3(0);
  // The copies' labels (all): block letters facing the first camera, the same
  // every frame, drawn after the copies.
  std::vector<gpu::DrawVertex> label_vertices_;
  // The skinned copies' normals: area-weighted per normal group from their posed
  // positions, as the PoseJob computes lrc's (the skinning functions rotate the
  // welded rest normals, which would smooth a flat-shaded character).
  std::vector<uint32_t> normal_group_;  // per render vertex
  std::vector<glm::vec3> group_normals_;
  std::vector<gpu::DrawVertex> skinned_vertices_;  // skinned here, then copied into the vertex buffer
  const char* lbs_side_ = "right";
  double dqs_ms_ = 0.0;
  double lbs_ms_ = 0.0;
};

// The "morph" scene: lrc-morph in-betweens played back, no lrc asset involved.
class MorphScene final : public Scene {
 public:
  static std::unique_ptr<MorphScene> load(const std::string& dir, std::string& error);
  void animate(float t) override;
  bool pose(gpu::DrawVertex* out, size_t capacity, std::string& error) override;
  const uint32_t* indices() const override { return clip_.indices.data(); }
  uint32_t index_count() const override { return uint32_t(clip_.indices.size()); }
  uint32_t vertex_count() const override { return uint32_t(clip_.frames[0].size()); }
  const char* timing_label() const override { return "playback"; }
  std::string state_label() const override;

 private:
  MorphScene() = default;
  MorphClip clip_;
};

// The built-in sample characters (made by lrc-make-samples, baked by lrc-bake).
// "arm" is the skinned sample (lrc-make-samples bakes it with its skeleton and clips).
constexpr const char* kSampleScenes[] = {"creature", "cactus", "figure", "arm"};
// The shape-interpolation scene: `path` is the folder of lrc-morph in-betweens.
constexpr const char* kMorphScene = "morph";

// `name` == kMorphScene: a MorphScene from the folder `path`; otherwise an
// AssetScene from the asset `path` with the motion set `name`. Null with a message
// in `error` on failure (e.g. options.clip names no clip of the asset).
std::unique_ptr<Scene> load_scene(const std::string& path, const std::string& name,
                                  const SceneOptions& options, std::string& error);
// Where handle h's pivot is this frame: pivot + translation (x_h = A (x_rest - p) + p + t).
glm::vec3 handle_pivot(const HandleState& h);
