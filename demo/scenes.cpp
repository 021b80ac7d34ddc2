#include "scenes.h"

#include <lrc/animation.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>

namespace {

constexpr float kTwoPi = 6.28318530718f;

// Shortest rotation taking unit-ish direction a to b.
glm::quat rotation_between(glm::vec3 a, glm::vec3 b) {
  a = glm::normalize(a);
  b = glm::normalize(b);
  float c = glm::dot(a, b);
  if (c > 0.99999f) return glm::quat(1, 0, 0, 0);
  if (c < -0.99999f) {
    glm::vec3 axis = glm::cross(a, std::fabs(a.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
    return glm::angleAxis(3.14159265f, glm::normalize(axis));
  }
  return glm::angleAxis(std::acos(c), glm::normalize(glm::cross(a, b)));
}

// Any unit vector perpendicular to d, preferring horizontal swing axes for vertical limbs.
glm::vec3 perpendicular(glm::vec3 d) {
  glm::vec3 axis = glm::cross(d, glm::vec3(0, 1, 0));
  if (glm::length(axis) < 1e-3f * glm::length(d)) axis = glm::cross(d, glm::vec3(1, 0, 0));
  return glm::normalize(axis);
}

// A dragged handle: position only (its pivot at pivot + drag_translation), the
// runtime infers the rotation.
void drag_transform(HandleState& h, lrc::HandleTransform& x) {
  x = lrc::transform_identity();
  x.position_only = 1;
  for (int c = 0; c < 3; ++c) x.translation[c] = h.drag_translation[c];
  h.rotation = glm::quat(1, 0, 0, 0);
  h.translation = h.drag_translation;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// Gameplay-like motion per sample character; unknown assets get an oscillating
// rotation about an axis perpendicular to pivot -> handle centroid.
void assign_motion(Scene& scene) {
  for (size_t i = 0; i < scene.handles.size(); ++i) {
    HandleState& h = scene.handles[i];
    Motion& m = h.motion;
    glm::vec3 d = h.rest_centroid - h.pivot;
    if (glm::length(d) < 1e-5f) d = h.rest_centroid - scene.centre;
    if (glm::length(d) < 1e-5f) d = glm::vec3(0, 1, 0);
    m.sway_axis = perpendicular(d);
    m.phase = 1.3f * float(i);
    const std::string& n = h.name;
    if (scene.name == "creature") {
      if (starts_with(n, "head/")) {  // nod and look around
        m.sway_axis = glm::vec3(1, 0, 0);
        m.sway_amplitude = 0.3f;
        m.sway_frequency = 0.45f;
        m.twist_amplitude = 0.5f;
        m.twist_frequency = 0.3f;
      } else if (n == "tentacle0/tip") {  // reach for a circling target
        m.reach_radius = 0.35f;
        m.reach_centre = glm::vec3(0.0f, 0.5f, 0.2f);
        m.reach_axis = glm::normalize(d);
        m.reach_frequency = 0.3f;
      } else {  // sweep sideways along the floor, a wave travelling round the body
        m.sway_axis = glm::vec3(0, 1, 0);
        m.sway_amplitude = 0.55f;
        m.sway_frequency = 0.55f;
        m.twist_amplitude = 0.4f;
      }
    } else if (scene.name == "cactus") {
      if (starts_with(n, "top/")) {  // wind sway
        m.sway_axis = glm::vec3(0, 0, 1);
        m.sway_amplitude = 0.3f;
        m.sway_frequency = 0.35f;
        m.twist_amplitude = 0.25f;
      } else if (n == "arm_left/tip") {  // grab at a passing bird
        m.reach_radius = 0.3f;
        m.reach_centre = glm::vec3(0.0f, 0.15f, 0.25f);
        m.reach_axis = glm::vec3(0, 1, 0);
        m.reach_frequency = 0.3f;
      } else {  // wave
        m.sway_amplitude = 0.5f;
        m.sway_frequency = 0.5f;
        m.twist_amplitude = 0.6f;
      }
    } else if (scene.name == "figure") {
      if (starts_with(n, "head/")) {  // look around, nod
        m.sway_axis = glm::vec3(1, 0, 0);
        m.sway_amplitude = 0.25f;
        m.sway_frequency = 0.4f;
        m.twist_amplitude = 0.8f;
        m.twist_frequency = 0.25f;
      } else if (n == "arm_right/hand") {  // reach up for a moving target
        m.reach_radius = 0.22f;
        m.reach_centre = glm::vec3(0.15f, 0.75f, 0.25f);
        m.reach_axis = glm::vec3(0, 0, 1);
        m.reach_frequency = 0.3f;
      } else if (starts_with(n, "arm_")) {
        m.sway_axis = glm::vec3(0, 0, 1);
        m.sway_amplitude = 0.6f;
        m.sway_frequency = 0.6f;
      } else if (starts_with(n, "leg_")) {  // walk cycle: legs in antiphase
        m.sway_axis = glm::vec3(1, 0, 0);
        m.sway_amplitude = 0.45f;
        m.sway_frequency = 0.7f;
        m.phase = n == "leg_left/foot" ? 0.0f : 3.14159f;
      }
    } else {
      m.sway_amplitude = 0.5f;
      m.sway_frequency = 0.4f;
    }
  }
}

}  // namespace

std::unique_ptr<MorphScene> MorphScene::load(const std::string& dir, std::string& error) {
  std::unique_ptr<MorphScene> scene(new MorphScene);
  if (!load_morph_clip(scene->clip_, dir, error)) return nullptr;
  scene->name = kMorphScene;
  const MorphClip& clip = scene->clip_;
  scene->centre = 0.5f * (clip.lo + clip.hi);
  scene->radius = 0.0f;
  for (const auto& frame : clip.frames)
    for (const gpu::DrawVertex& v : frame)
      scene->radius = std::max(
          scene->radius, glm::length(glm::vec3(v.position[0], v.position[1], v.position[2]) - scene->centre));
  scene->radius = std::max(scene->radius * 1.02f, 1e-3f);
  // Accent = 1 tints the linear-interpolation copy.
  scene->surface.resize(clip.frames[0].size());
  for (size_t v = 0; v < scene->surface.size(); ++v)
    scene->surface[v] = {v < clip.copy_vertex_count ? 0.0f : 1.0f, 0.0f, 0.0f, 0.0f};
  scene->floor_y = clip.lo.y;
  scene->footprint = 0.5f * glm::vec2(clip.hi.x - clip.lo.x, clip.hi.z - clip.lo.z);
  scene->base_color = glm::vec3(0.2f, 0.5f, 0.62f);      // rotation-aware
  scene->accent_color = glm::vec3(0.78f, 0.36f, 0.28f);  // linear
  scene->camera_yaw = 0.0f;
  scene->camera_pitch = 0.12f;
  morph_clip_animate(scene->clip_, 0.0f);
  return scene;
}

void MorphScene::animate(float t) { morph_clip_animate(clip_, t); }

bool MorphScene::pose(gpu::DrawVertex* out, size_t capacity, std::string& error) {
  if (capacity < clip_.frames[0].size()) {
    error = "morph playback: the vertex buffer holds " + std::to_string(capacity) +
            " vertices, the in-betweens have " + std::to_string(clip_.frames[0].size());
    return false;
  }
  auto start = std::chrono::steady_clock::now();
  if (!morph_clip_pose(clip_, out, capacity)) {
    error = "morph playback: no in-betweens loaded";
    return false;
  }
  frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return true;
}

std::string MorphScene::state_label() const {
  char label[96];
  std::snprintf(label, sizeof label, "t %.2f: rotation-aware (blue)%s", double(clip_.t),
                clip_.copies == 2 ? " vs linear (red)" : "");
  return label;
}

// The framing of the rest mesh: bounding-box centre, the radius around it (with
// room for bending), the floor under it and its footprint.
void AssetScene::frame_rest_mesh() {
  const uint32_t vertex_count = lrc::asset_vertex_count(asset_);
  const float* rest = lrc::asset_rest_positions(asset_);
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (uint32_t v = 0; v < vertex_count; ++v) {
    glm::vec3 p(rest[3 * v], rest[3 * v + 1], rest[3 * v + 2]);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  centre = 0.5f * (lo + hi);
  radius = 0.0f;
  for (uint32_t v = 0; v < vertex_count; ++v)
    radius = std::max(radius, glm::length(glm::vec3(rest[3 * v], rest[3 * v + 1], rest[3 * v + 2]) - centre));
  radius = std::max(radius * 1.08f, 1e-3f);  // room for bending
  floor_y = lo.y;
  footprint = 0.5f * glm::vec2(hi.x - lo.x, hi.z - lo.z);
}

// Each handle's name, pivot and rest vertices (one render vertex each, to read them
// back), and the surface attributes: accent = 1 on handle vertices.
void AssetScene::read_handles() {
  const uint32_t vertex_count = lrc::asset_vertex_count(asset_);
  const uint32_t render_count = lrc::asset_render_vertex_count(asset_);
  const float* rest = lrc::asset_rest_positions(asset_);
  std::vector<float> is_handle(vertex_count, 0.0f);
  handles.resize(lrc::asset_handle_count(asset_));
  for (uint32_t i = 0; i < handles.size(); ++i) {
    HandleState& h = handles[i];
    lrc::asset_handle_info(asset_, i, &h.info);
    lrc::RoiInfo roi = {};
    lrc::asset_roi_info(asset_, h.info.roi, &roi);
    h.name = std::string(roi.name ? roi.name : "?") + "/" + (h.info.name ? h.info.name : "?");
    h.pivot = glm::vec3(h.info.pivot[0], h.info.pivot[1], h.info.pivot[2]);
    glm::vec3 sum(0);
    for (uint32_t k = 0; k < h.info.vertex_count; ++k) {
      uint32_t v = h.info.vertices[k];
      h.rest_vertices.push_back(glm::vec3(rest[3 * v], rest[3 * v + 1], rest[3 * v + 2]));
      sum += h.rest_vertices.back();
      is_handle[v] = 1.0f;
    }
    h.rest_centroid = h.info.vertex_count ? sum / float(h.info.vertex_count) : h.pivot;
    h.posed_vertices = h.rest_vertices;
  }
  const uint32_t* render_to_vertex = lrc::asset_render_to_vertex(asset_);
  // One render vertex per welded vertex (the first one), to read handle vertices back.
  std::vector<uint32_t> first_render(vertex_count, 0);
  for (uint32_t r = render_count; r-- > 0;) first_render[render_to_vertex[r]] = r;
  for (HandleState& h : handles)
    for (uint32_t k = 0; k < h.info.vertex_count; ++k)
      h.render_vertices.push_back(first_render[h.info.vertices[k]]);
  surface.resize(render_count);
  for (uint32_t r = 0; r < render_count; ++r) surface[r] = {is_handle[render_to_vertex[r]], 0.0f, 0.0f, 0.0f};
}

// The sample characters' colours; any other asset gets a neutral grey.
void AssetScene::pick_colours(const std::string& motion) {
  if (motion == "creature") {
    base_color = glm::vec3(0.55f, 0.22f, 0.45f);
    accent_color = glm::vec3(0.95f, 0.65f, 0.2f);
  } else if (motion == "cactus") {
    base_color = glm::vec3(0.16f, 0.42f, 0.14f);
    accent_color = glm::vec3(0.85f, 0.35f, 0.5f);
  } else if (motion == "figure") {
    base_color = glm::vec3(0.25f, 0.4f, 0.7f);
    accent_color = glm::vec3(0.95f, 0.55f, 0.25f);
  } else {
    base_color = glm::vec3(0.6f, 0.6f, 0.62f);
    accent_color = glm::vec3(0.9f, 0.45f, 0.2f);
  }
}

std::unique_ptr<AssetScene> AssetScene::load(const std::string& path, const std::string& motion,
                                             const SceneOptions& options, std::string& error) {
  std::unique_ptr<AssetScene> scene(new AssetScene);
  lrc::Status status = lrc::load_asset_file(path.c_str(), &scene->asset_);
  if (status != lrc::Status::ok) {
    error = "cannot load " + path + ": " + lrc::status_message(status);
    return nullptr;
  }
  scene->name = motion;
  scene->frame_rest_mesh();
  scene->read_handles();
  scene->transforms_.assign(scene->handles.size(), lrc::transform_identity());
  scene->workspace_size_ =
      lrc::pose_workspace_size(scene->asset_);  // already a multiple of kWorkspaceAlignment
  scene->workspace_ = scene->workspace_size_
                          ? ::operator new(scene->workspace_size_, std::align_val_t(lrc::kWorkspaceAlignment))
                          : nullptr;
  scene->pick_colours(motion);
  assign_motion(*scene);
  if (!options.source.empty() && !scene->apply_material(options.source, error)) return nullptr;
  if (lrc::asset_joint_count(scene->asset_) > 0) {
    if (!scene->setup_skinning(options, error)) return nullptr;
  } else if (!options.clip.empty()) {
    error = path + " has no skeleton, so no clip " + options.clip +
            " (bake a skinned glTF with lrc-bake --rig skin)";
    return nullptr;
  }
  return scene;
}

// The engine's own material load (material.h): the source glTF's base colour factor,
// and its texture sampled with the asset's UV set (per render vertex, so UV seams
// stay as authored).
bool AssetScene::apply_material(const std::string& source, std::string& error) {
  const uint32_t render_count = lrc::asset_render_vertex_count(asset_);
  std::vector<float> rest(3 * size_t(render_count));
  const uint32_t* to_vertex = lrc::asset_render_to_vertex(asset_);
  const float* welded = lrc::asset_rest_positions(asset_);
  for (uint32_t r = 0; r < render_count; ++r)
    for (int c = 0; c < 3; ++c) rest[3 * r + c] = welded[3 * to_vertex[r] + c];
  if (!load_base_color(source, material, error, rest)) return false;
  // The import the asset was baked from (lrc-bake's default: mesh 0 and the meshes on
  // its skin, or one mesh alone, --mesh N), else mesh 0 alone per node instancing it,
  // every vertex textured.
  const bool character = material.mesh != -2;
  if (!character && (material.source_vertex_count == 0 || render_count % material.source_vertex_count != 0)) {
    error = "--source " + source + ": its mesh 0 has " + std::to_string(material.source_vertex_count) +
            " vertices, the asset " + std::to_string(render_count) +
            " render vertices: not the file it was baked from (no import of it, by default or one mesh "
            "alone, has the asset's render vertices at its rest positions)";
    return false;
  }
  base_color = glm::vec3(material.factor);
  if (material.width && uint32_t(material.tex_coord) >= lrc::asset_uv_set_count(asset_)) {
    material.warnings.push_back("the asset has no UV set " + std::to_string(material.tex_coord) +
                                ": texture not drawn");
    material.width = material.height = 0;
    material.rgba.clear();
  }
  if (material.width) {
    const float* uv = lrc::asset_render_uvs(asset_, uint32_t(material.tex_coord));
    for (uint32_t r = 0; r < render_count; ++r) {
      surface[r].u = uv[2 * r];
      surface[r].v = uv[2 * r + 1];
      surface[r].textured = !character || material.character_textured[r] ? 1.0f : 0.0f;
    }
  }
  std::printf("lrc-demo: --source %s: %s\n", source.c_str(), material.description.c_str());
  for (const std::string& w : material.warnings)
    std::printf("lrc-demo: --source %s: %s\n", source.c_str(), w.c_str());
  return true;
}

// The clip --clip names (empty: the first; "none", unless a clip is so named: the
// procedural motion); false when the asset has no such clip, naming those it has.
bool AssetScene::pick_clip(const std::string& clip, std::string& error) {
  const uint32_t clip_count = lrc::asset_animation_count(asset_);
  const bool procedural = clip == "none" && lrc::find_animation(asset_, "none") < 0;
  if (procedural || (clip.empty() && clip_count == 0)) return true;
  clip_ = clip.empty() ? 0 : lrc::find_animation(asset_, clip.c_str());
  if (clip_ < 0) {
    std::string names;
    for (uint32_t c = 0; c < clip_count; ++c) {
      lrc::AnimationInfo info = {};
      lrc::asset_animation_info(asset_, c, &info);
      names += std::string(names.empty() ? "" : ", ") + info.name;
    }
    error =
        "--clip " + clip + ": the asset has no such clip (it has: " + (names.empty() ? "none" : names) + ")";
    return false;
  }
  lrc::AnimationInfo info = {};
  lrc::asset_animation_info(asset_, uint32_t(clip_), &info);
  clip_name_ = info.name;
  clip_duration_ = info.duration;
  return true;
}

// The procedural motion's twist axis per driving non-root joint, in its own frame:
// towards its first child (the child's rest translation), else along its own bone
// (its translation from the parent, brought into its frame); zero: not moved.
void AssetScene::find_bone_axes() {
  const uint32_t joint_count = lrc::asset_joint_count(asset_);
  bone_axis_.assign(joint_count, glm::vec3(0));
  for (uint32_t j = 0; j < joint_count; ++j) {
    lrc::JointInfo info = {};
    lrc::asset_joint_info(asset_, j, &info);
    if (info.handle < 0 || info.parent < 0) continue;
    const float* t = info.rest.translation;
    const float* r = info.rest.rotation;
    glm::vec3 axis = glm::inverse(glm::quat(r[3], r[0], r[1], r[2])) * glm::vec3(t[0], t[1], t[2]);
    for (uint32_t k = j + 1; k < joint_count; ++k) {
      lrc::JointInfo child = {};
      lrc::asset_joint_info(asset_, k, &child);
      if (child.parent != int32_t(j)) continue;
      axis = glm::vec3(child.rest.translation[0], child.rest.translation[1], child.rest.translation[2]);
      break;
    }
    bone_axis_[j] = glm::length(axis) > 0.0f ? glm::normalize(axis) : glm::vec3(0, 1, 0);
  }
}

// Stripes around the skinned arm's bone (along z, through the rest centroid) make
// its twist visible; other characters keep the handle tint.
void AssetScene::paint_arm_stripes() {
  const float* rest = lrc::asset_rest_positions(asset_);
  const uint32_t* render_to_vertex = lrc::asset_render_to_vertex(asset_);
  glm::vec2 axis(0);
  for (uint32_t v = 0; v < lrc::asset_vertex_count(asset_); ++v)
    axis += glm::vec2(rest[3 * v], rest[3 * v + 1]);
  axis /= float(std::max(1u, lrc::asset_vertex_count(asset_)));
  for (size_t r = 0; r < surface.size(); ++r) {
    const float* p = rest + 3 * render_to_vertex[r];
    const float angle = std::atan2(p[1] - axis.y, p[0] - axis.x);
    surface[r].accent = std::fmod(angle / kTwoPi * 6.0f + 6.5f, 2.0f) < 1.0f ? 1.0f : 0.0f;
  }
  base_color = glm::vec3(0.72f, 0.62f, 0.5f);
  accent_color = glm::vec3(0.25f, 0.35f, 0.6f);
  camera_yaw = 1.5707963f;
}

bool AssetScene::setup_skinning(const SceneOptions& options, std::string& error) {
  const uint32_t joint_count = lrc::asset_joint_count(asset_);
  skin_workspace_size_ = lrc::skin_workspace_size(asset_);
  if (skin_workspace_size_ == 0) {
    error = "the asset has a skeleton but no skin weights (SKIN section): rebake it with lrc-bake --rig skin";
    return false;
  }
  skinned_ = true;
  view_ = options.skin_view;
  if (!pick_clip(options.clip, error)) return false;
  rest_locals_.resize(joint_count);
  lrc::joint_rest_locals(asset_, rest_locals_.data(), joint_count);
  find_bone_axes();
  locals_ = rest_locals_;
  joint_worlds_.assign(16 * size_t(joint_count), 0.0f);
  rotation_vectors_.assign(3 * size_t(joint_count), 0.0f);
  unwrap_.assign(3 * size_t(joint_count), 0.0f);
  lrc::JointTwist none{};  // the identity: twists that do nothing until the first animate()
  for (int k = 0; k < 12; k += 5) none.whole[k] = none.frame[k] = none.inverse[k] = 1.0f;
  twists_.assign(lrc::asset_has_twist(asset_) ? size_t(joint_count) : 0, none);
  skin_workspace_ = ::operator new(skin_workspace_size_, std::align_val_t(lrc::kWorkspaceAlignment));
  if (name == "arm") paint_arm_stripes();
  {  // the skinned copies' normal groups (render vertex -> group)
    const uint32_t render_count = lrc::asset_render_vertex_count(asset_);
    const uint32_t* groups = lrc::asset_normal_groups(asset_);
    const uint32_t* group_of = groups ? groups : lrc::asset_render_to_vertex(asset_);
    normal_group_.assign(group_of, group_of + render_count);
    skinned_vertices_.resize(render_count);
    group_normals_.assign(
        render_count ? *std::max_element(normal_group_.begin(), normal_group_.end()) + 1 : 0, glm::vec3(0));
  }
  if (view_ == SkinView::both || view_ == SkinView::all) lay_out_copies();
  return true;
}

// Both or all: the lrc result where the asset is, the skinned copies beside it
// along the screen's right (or, for a long horizontal mesh, above it), each
// copy_offset_ further; the framing, footprint and index buffer cover them all.
void AssetScene::lay_out_copies() {
  const glm::vec3 right(std::cos(camera_yaw), 0.0f, -std::sin(camera_yaw));
  const float* rest = lrc::asset_rest_positions(asset_);
  float lo_r = 1e30f, hi_r = -1e30f, lo_y = 1e30f, hi_y = -1e30f;
  for (uint32_t v = 0; v < lrc::asset_vertex_count(asset_); ++v) {
    const glm::vec3 p(rest[3 * v], rest[3 * v + 1], rest[3 * v + 2]);
    lo_r = std::min(lo_r, glm::dot(p, right));
    hi_r = std::max(hi_r, glm::dot(p, right));
    lo_y = std::min(lo_y, p.y);
    hi_y = std::max(hi_y, p.y);
  }
  const float width = hi_r - lo_r, height = hi_y - lo_y;
  if (width <= 2.5f * height) {
    copy_offset_ = right * (1.25f * width + 0.1f * height);
  } else {
    copy_offset_ = glm::vec3(0, 1.6f * height + 0.05f * width, 0);
    lbs_side_ = "above";
  }
  copies_ = view_ == SkinView::all ? 3 : 2;
  const float half_span = 0.5f * float(copies_ - 1);
  centre += half_span * copy_offset_;
  radius += half_span * glm::length(copy_offset_);
  const uint32_t render_count = lrc::asset_render_vertex_count(asset_);
  const uint32_t* indices = lrc::asset_render_indices(asset_);
  const uint32_t index_count = 3 * lrc::asset_face_count(asset_);
  copy_indices_.clear();
  for (uint32_t c = 0; c < copies_; ++c)
    for (uint32_t k = 0; k < index_count; ++k) copy_indices_.push_back(indices[k] + c * render_count);
  surface.resize(copies_ * size_t(render_count));
  for (uint32_t c = 1; c < copies_; ++c)
    std::copy(surface.begin(), surface.begin() + render_count, surface.begin() + c * size_t(render_count));
  if (copy_offset_.y == 0.0f) footprint.x += half_span * glm::length(copy_offset_);
  if (view_ != SkinView::all) return;
  for (uint32_t c = 1; c < copies_; ++c)
    for (const HandleState& h : handles)
      marks.emplace_back(std::string(c == 1 ? "dqs@" : "lbs@") + h.name,
                         h.rest_centroid + float(c) * copy_offset_);
  add_labels(right, lo_r, hi_r, lo_y, hi_y);
}

namespace {

// 5x7 block letters for the labels, rows from the top, bit 4 = the left column.
struct Glyph {
  char letter;
  uint8_t rows[7];
};
constexpr Glyph kGlyphs[] = {
    {'B', {0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e}}, {'C', {0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e}},
    {'D', {0x1e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1e}}, {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f}},
    {'Q', {0x0e, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0d}}, {'R', {0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11}},
    {'S', {0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e}},
};
constexpr const char* kCopyLabels[] = {"LRC", "DQS", "LBS"};  // copy order: lrc, then DQS, then LBS
constexpr float kGlyphCells = 6.0f;                           // 5 columns and a gap

const Glyph* find_glyph(char c) {
  for (const Glyph& g : kGlyphs)
    if (g.letter == c) return &g;
  return nullptr;
}

}  // namespace

// One block-letter label per copy (all): in the plane facing the first camera
// (screen right and up), above each copy, or left of it when the copies are
// stacked; each lit cell a double-sided quad in the accent colour.
void AssetScene::add_labels(const glm::vec3& right, float lo_r, float hi_r, float lo_y, float hi_y) {
  const float height = hi_y - lo_y;
  const bool stacked = copy_offset_.y != 0.0f;
  const float letter = stacked ? 1.2f * height : 0.12f * height;  // letter height
  const float cell = letter / 7.0f, label_width = 3.0f * kGlyphCells * cell;
  const glm::vec3 up(0, 1, 0), facing = glm::cross(right, up);
  const glm::vec3 base = centre - 0.5f * float(copies_ - 1) * copy_offset_;  // the rest mesh's framing centre
  const float left = stacked ? lo_r - label_width - 0.3f * letter : 0.5f * (lo_r + hi_r) - 0.5f * label_width;
  const float bottom = stacked ? 0.5f * (lo_y + hi_y) - 0.5f * letter : hi_y + 0.1f * height;
  const glm::vec3 origin = base + right * (left - glm::dot(base, right)) + up * (bottom - base.y);
  const uint32_t first = copies_ * lrc::asset_render_vertex_count(asset_);
  for (uint32_t c = 0; c < copies_; ++c) {
    const char* text = kCopyLabels[c];
    marks.emplace_back(
        std::string("label@") + text,
        origin + float(c) * copy_offset_ + right * (0.5f * label_width - 0.5f * cell) + up * (0.5f * letter));
    for (int k = 0; text[k]; ++k) {
      const Glyph* g = find_glyph(text[k]);
      for (int row = 0; g && row < 7; ++row)
        for (int col = 0; col < 5; ++col) {
          if (!(g->rows[row] >> (4 - col) & 1)) continue;
          const glm::vec3 corner = origin + float(c) * copy_offset_ +
                                   right * (cell * (kGlyphCells * float(k) + float(col))) +
                                   up * (cell * float(6 - row));
          const uint32_t v = first + uint32_t(label_vertices_.size());
          for (int q = 0; q < 4; ++q) {
            const glm::vec3 p =
                corner + right * (cell * float(q == 1 || q == 2)) + up * (cell * float(q >= 2));
            label_vertices_.push_back({{p.x, p.y, p.z}, {facing.x, facing.y, facing.z}});
          }
          for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u, 0u, 2u, 1u, 0u, 3u, 2u}) copy_indices_.push_back(v + i);
        }
    }
  }
  gpu::SurfaceVertex flat = {0.0f, 0.0f, 0.0f, 0.0f};
  flat.label = 1.0f;
  surface.resize(surface.size() + label_vertices_.size(), flat);
  if (!stacked)  // a row: one copy's framing radius up and down, the labels above it
    frame_half_height =
        radius - 0.5f * float(copies_ - 1) * glm::length(copy_offset_) + letter + 0.1f * height;
  radius += stacked ? label_width : letter + 0.1f * height;
}

AssetScene::~AssetScene() {
  if (workspace_) ::operator delete(workspace_, std::align_val_t(lrc::kWorkspaceAlignment));
  if (skin_workspace_) ::operator delete(skin_workspace_, std::align_val_t(lrc::kWorkspaceAlignment));
  lrc::destroy_asset(asset_);
}

std::unique_ptr<Scene> load_scene(const std::string& path, const std::string& name,
                                  const SceneOptions& options, std::string& error) {
  if (name == kMorphScene) return MorphScene::load(path, error);
  return AssetScene::load(path, name, options, error);
}

// The engine's animation system, through the runtime: the clip's joint locals at
// t (looped), or without a clip a procedural bend of every driving joint about
// its local x axis and a twist about its local y (0 at t = 0); then forward
// kinematics and the handle transforms (rotation vectors beyond 180 degrees).
void AssetScene::animate_skeleton(float t) {
  std::copy(rest_locals_.begin(), rest_locals_.end(), locals_.begin());
  animate_status_ = lrc::Status::ok;
  if (clip_ >= 0) {
    const float previous = clip_time_;
    clip_time_ = clip_duration_ > 0.0f ? std::fmod(t, clip_duration_) : 0.0f;
    if (clip_time_ < previous)
      std::fill(unwrap_.begin(), unwrap_.end(), 0.0f);  // looped: the clip starts over
    animate_status_ =
        lrc::sample_animation(asset_, uint32_t(clip_), clip_time_, locals_.data(), locals_.size());
  } else {
    clip_time_ = t;
    const float ease = std::min(t, 1.0f);
    for (size_t j = 0; j < locals_.size(); ++j) {
      const glm::vec3 axis = bone_axis_[j];
      if (axis == glm::vec3(0)) continue;
      const float bend = ease * 0.5f * std::sin(kTwoPi * 0.4f * t + 1.3f * float(j));
      const float twist = ease * 1.5f * std::sin(kTwoPi * 0.25f * t);
      const float* r = locals_[j].rotation;
      const glm::quat q = glm::quat(r[3], r[0], r[1], r[2]) * glm::angleAxis(bend, perpendicular(axis)) *
                          glm::angleAxis(twist, axis);
      locals_[j].rotation[0] = q.x, locals_[j].rotation[1] = q.y, locals_[j].rotation[2] = q.z,
      locals_[j].rotation[3] = q.w;
    }
  }
  if (animate_status_ == lrc::Status::ok && !twists_.empty())
    animate_status_ = lrc::handle_transforms_and_twists_from_joints(
        asset_, locals_.data(), locals_.size(), joint_worlds_.data(), rotation_vectors_.data(),
        transforms_.data(), transforms_.size(), twists_.data(), twists_.size(), unwrap_.data());
  else if (animate_status_ == lrc::Status::ok)
    animate_status_ = lrc::handle_transforms_from_joints(
        asset_, locals_.data(), locals_.size(), joint_worlds_.data(), rotation_vectors_.data(),
        transforms_.data(), transforms_.size(), unwrap_.data());
  for (size_t i = 0; i < handles.size(); ++i) {
    HandleState& h = handles[i];
    if (h.dragged) {
      drag_transform(h, transforms_[i]);
      continue;
    }
    h.rotation = glm::quat(1, 0, 0, 0);  // not needed by the demo: the joints give A
    h.translation = glm::vec3(transforms_[i].translation[0], transforms_[i].translation[1],
                              transforms_[i].translation[2]);
  }
}

void AssetScene::animate(float t) {
  if (skinned_) return animate_skeleton(t);
  // Ease in over the first second so t = 0 is exactly the rest pose.
  float ease = std::min(t, 1.0f);
  ease = ease * ease * (3.0f - 2.0f * ease);
  for (size_t i = 0; i < handles.size(); ++i) {
    HandleState& h = handles[i];
    if (h.dragged) {
      drag_transform(h, transforms_[i]);
      continue;
    }
    const Motion& m = h.motion;
    glm::vec3 d = h.rest_centroid - h.pivot;
    float length = glm::length(d);
    glm::vec3 axis = length > 1e-6f ? d / length : glm::vec3(0, 1, 0);
    float twist = ease * m.twist_amplitude * std::sin(kTwoPi * m.twist_frequency * t + 0.7f * m.phase);
    glm::quat q_twist = glm::angleAxis(twist, axis);

    if (m.reach_radius > 0.0f && length > 1e-6f) {
      glm::vec3 u = perpendicular(m.reach_axis), w = glm::cross(m.reach_axis, u);
      float a = kTwoPi * m.reach_frequency * t;
      glm::vec3 circle = m.reach_centre + m.reach_radius * (u * std::sin(a) + w * (1.0f - std::cos(a)));
      glm::vec3 target = h.rest_centroid + ease * circle;
      // Keep the limb length plausible: the tip reaches, the limb neither tears nor crumples.
      glm::vec3 to = target - h.pivot;
      float reach_length = std::clamp(glm::length(to), 0.6f * length, 1.25f * length);
      to = glm::length(to) > 1e-6f ? glm::normalize(to) * reach_length : d;
      h.rotation = rotation_between(d, to) * q_twist;
      // x = A (x_rest - pivot) + pivot + t: put the centroid on pivot + to.
      h.translation = (h.pivot + to) - (h.rotation * d + h.pivot);
    } else {
      float sway = ease * m.sway_amplitude * std::sin(kTwoPi * m.sway_frequency * t + m.phase);
      h.rotation = glm::angleAxis(sway, m.sway_axis) * q_twist;
      h.translation = glm::vec3(0);
    }
    float q[4] = {h.rotation.x, h.rotation.y, h.rotation.z, h.rotation.w};
    float tr[3] = {h.translation.x, h.translation.y, h.translation.z};
    transforms_[i] = lrc::transform_quaternion(q, 1.0f, tr);
  }
}

// Linear blend (dqs: dual quaternion) skinning of this frame's joint world matrices
// into `dest`, shifted by `offset`, with normals per normal group from the skinned
// positions; its time in `ms`.
bool AssetScene::skin_copy(bool dqs, const glm::vec3& offset, gpu::DrawVertex* dest, double& ms,
                           std::string& error) {
  const size_t render_count = lrc::asset_render_vertex_count(asset_);
  gpu::DrawVertex* target = skinned_vertices_.data();  // cached memory: the normals read it back
  lrc::VertexOutput output;
  output.positions = target->position;
  output.position_stride = sizeof(gpu::DrawVertex);
  output.normals = nullptr;  // per normal group from the skinned positions, below
  output.normal_stride = sizeof(gpu::DrawVertex);
  output.vertex_count = render_count;
  auto start = std::chrono::steady_clock::now();
  const lrc::Status status = dqs ? lrc::skin_dual_quaternion(asset_, joint_worlds_.data(), locals_.size(),
                                                             skin_workspace_, skin_workspace_size_, output)
                                 : lrc::skin_linear_blend(asset_, joint_worlds_.data(), locals_.size(),
                                                          skin_workspace_, skin_workspace_size_, output);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (status != lrc::Status::ok) {
    error = std::string(dqs ? "skin_dual_quaternion" : "skin_linear_blend") +
            " failed: " + lrc::status_message(status);
    return false;
  }
  std::fill(group_normals_.begin(), group_normals_.end(), glm::vec3(0));
  const uint32_t* tri = lrc::asset_render_indices(asset_);
  for (uint32_t f = 0; f < lrc::asset_face_count(asset_); ++f, tri += 3) {
    const float* a = target[tri[0]].position;
    const float* b = target[tri[1]].position;
    const float* c = target[tri[2]].position;
    const glm::vec3 pa(a[0], a[1], a[2]);
    const glm::vec3 n = glm::cross(glm::vec3(b[0], b[1], b[2]) - pa, glm::vec3(c[0], c[1], c[2]) - pa);
    for (int k = 0; k < 3; ++k) group_normals_[normal_group_[tri[k]]] += n;
  }
  for (size_t r = 0; r < render_count; ++r) {
    const glm::vec3 n = group_normals_[normal_group_[r]];
    const float length = glm::length(n);
    for (int c = 0; c < 3; ++c) {
      target[r].position[c] += offset[c];
      target[r].normal[c] = length > 0.0f ? n[c] / length : 0.0f;
    }
  }
  std::copy(skinned_vertices_.begin(), skinned_vertices_.end(), dest);
  return true;
}

// The PoseJob into the first `capacity` vertices of `out`, timed in frame_ms.
bool AssetScene::run_pose_job(gpu::DrawVertex* out, size_t capacity, std::string& error) {
  lrc::PoseJob job;
  job.asset = asset_;
  job.handles = transforms_.data();
  job.handle_count = transforms_.size();
  job.blend = blend_;
  job.iterations = iterations();
  job.tolerance = lrc::kRecommendedTolerance;  // iterations() is the frame's cap; a ROI stops once converged
  job.workspace = workspace_;
  job.workspace_size = workspace_size_;
  job.output.positions = out->position;
  job.output.position_stride = sizeof(gpu::DrawVertex);
  job.output.normals = out->normal;
  job.output.normal_stride = sizeof(gpu::DrawVertex);
  job.output.vertex_count = capacity;
  if (skinned_ && !twists_.empty()) job.twists = twists_.data(), job.twist_count = twists_.size();
  auto start = std::chrono::steady_clock::now();
  lrc::Status status = job.run();
  frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (status != lrc::Status::ok) {
    error = std::string("PoseJob failed: ") + lrc::status_message(status);
    return false;
  }
  last_output_ = out;
  iterations_used_ = 0;
  for (uint32_t r = 0; r < lrc::asset_roi_count(asset_); ++r)
    iterations_used_ = std::max(iterations_used_, job.iterations_used(r));
  for (HandleState& h : handles)  // where a dragged handle went, for the drag's closed loop
    if (h.dragged) read_back(h, out);
  return true;
}

bool AssetScene::pose(gpu::DrawVertex* out, size_t capacity, std::string& error) {
  if (!skinned_) return run_pose_job(out, capacity, error);
  if (animate_status_ != lrc::Status::ok) {
    error = std::string("clip sampling / handle transforms from joints failed: ") +
            lrc::status_message(animate_status_);
    return false;
  }
  if (capacity < vertex_count()) {
    error = "the vertex buffer holds " + std::to_string(capacity) + " vertices, the scene draws " +
            std::to_string(vertex_count());
    return false;
  }
  frame_ms = 0.0;
  const size_t render_count = lrc::asset_render_vertex_count(asset_);
  switch (view_) {
    case SkinView::lbs:
    case SkinView::dqs:
      if (!skin_copy(view_ == SkinView::dqs, glm::vec3(0), out, view_ == SkinView::dqs ? dqs_ms_ : lbs_ms_,
                     error))
        return false;
      last_output_ = out;
      return true;
    case SkinView::both:
      if (!skin_copy(false, copy_offset_, out + render_count, lbs_ms_, error)) return false;
      break;
    case SkinView::all:
      if (!skin_copy(true, copy_offset_, out + render_count, dqs_ms_, error) ||
          !skin_copy(false, 2.0f * copy_offset_, out + 2 * render_count, lbs_ms_, error))
        return false;
      std::copy(label_vertices_.begin(), label_vertices_.end(), out + 3 * render_count);
      break;
    case SkinView::lrc:
      break;
  }
  return run_pose_job(out, render_count, error);
}

void AssetScene::read_back(HandleState& h, const gpu::DrawVertex* out) {
  for (size_t k = 0; k < h.render_vertices.size(); ++k) {
    const float* p = out[h.render_vertices[k]].position;
    h.posed_vertices[k] = glm::vec3(p[0], p[1], p[2]);
  }
}

void AssetScene::read_back_handles() {
  if (last_output_)
    for (HandleState& h : handles) read_back(h, last_output_);
}

const uint32_t* AssetScene::indices() const {
  return copies_ > 1 ? copy_indices_.data() : lrc::asset_render_indices(asset_);
}
uint32_t AssetScene::index_count() const {
  return copies_ > 1 ? uint32_t(copy_indices_.size()) : 3 * lrc::asset_face_count(asset_);
}
uint32_t AssetScene::vertex_count() const {
  return copies_ * lrc::asset_render_vertex_count(asset_) + uint32_t(label_vertices_.size());
}
void AssetScene::toggle_blend() {
  blend_ = blend_ == lrc::Blend::rotation ? lrc::Blend::linear : lrc::Blend::rotation;
}
void AssetScene::set_iterations(uint32_t iterations) {
  // 0 turns refinement off; the toggle then brings back the recommended count.
  refine_ = iterations > 0;
  iterations_ = iterations > 0 ? iterations : lrc::kRecommendedIterations;
}
std::string AssetScene::state_label() const {
  char label[256];
  if (skinned_) {
    char clip[96];
    if (clip_ >= 0)
      std::snprintf(clip, sizeof clip, "clip %s %.2f/%.2f s", clip_name_.c_str(), double(clip_time_),
                    double(clip_duration_));
    else
      std::snprintf(clip, sizeof clip, "no clip: procedural bend + twist %.2f s", double(clip_time_));
    const char* refine = iterations() > 0 ? "refine" : "one-shot";
    if (view_ == SkinView::both)
      std::snprintf(label, sizeof label, "%s | lrc (%s %u/%u it) beside LBS (%s, %.3f ms)", clip, refine,
                    iterations_used_, iterations(), lbs_side_, lbs_ms_);
    else if (view_ == SkinView::all)
      std::snprintf(label, sizeof label, "%s | %s: lrc %.3f ms (%s %u/%u it) | DQS %.3f ms | LBS %.3f ms",
                    clip, copy_offset_.y == 0.0f ? "left to right" : "bottom to top", frame_ms, refine,
                    iterations_used_, iterations(), dqs_ms_, lbs_ms_);
    else if (view_ == SkinView::lrc)
      std::snprintf(label, sizeof label, "%s | lrc only (%s %u/%u it)", clip, refine, iterations_used_,
                    iterations());
    else
      std::snprintf(label, sizeof label, "%s | %s only (%.3f ms)", clip,
                    view_ == SkinView::dqs ? "DQS" : "LBS", view_ == SkinView::dqs ? dqs_ms_ : lbs_ms_);
    return label;
  }
  if (iterations() > 0)
    std::snprintf(label, sizeof label, "blend %s | refine %u/%u it",
                  blend_ == lrc::Blend::rotation ? "rotation" : "linear", iterations_used_, iterations());
  else
    std::snprintf(label, sizeof label, "blend %s | one-shot",
                  blend_ == lrc::Blend::rotation ? "rotation" : "linear");
  return label;
}

glm::vec3 handle_pivot(const HandleState& h) { return h.pivot + h.translation; }
